// GL's rules for the values a user can drag or type, mirroring fflight/state/validate.py and
// the scene checks (fflight/scene/document.py): the same limits and the same words, so the
// page refuses a value exactly where fflight — and GL — would, and says why.  The server
// checks again (POST /api/validate, /api/program); these are for an answer at once.

const INVALID_VALUE = "GL would raise GL_INVALID_VALUE";
const MAX_VIEWPORT = 16384;

// ["lights", 2, "position", 1] → "lights[2].position[1]"
export function pathText(path) {
  let out = "";
  for (const key of path) {
    if (typeof key === "number") out += `[${key}]`;
    else out += out ? "." + key : key;
  }
  return out;
}

// A number as Python's repr writes a float (130 → 130.0), as fflight's messages show it.
export function pyFloat(v) {
  if (typeof v !== "number") return JSON.stringify(v);
  if (!Number.isFinite(v)) return Number.isNaN(v) ? "nan" : v > 0 ? "inf" : "-inf";
  return Number.isInteger(v) ? v.toFixed(1) : String(v);
}

function fieldOf(path) {
  for (let i = path.length - 1; i >= 0; i--) if (typeof path[i] === "string") return [path[i], i];
  return ["", -1];
}

function refuse(path, value, allowed, gl = null, shown = pyFloat(value)) {
  return { path: pathText(path), value, allowed, gl_error: gl, message: `${pathText(path)} = ${shown}: ${allowed}` };
}

// null when GL accepts `value` at `path` of `scene`, else {path, value, allowed, gl_error, message}.
export function check(path, value, scene) {
  const [field, at] = fieldOf(path);
  const fieldPath = path.slice(0, at + 1);
  if (typeof value !== "number") return null;           // booleans and names come from menus
  if (!Number.isFinite(value)) {
    return refuse(fieldPath, value, "expected a finite number; non-finite values are meaningless to GL");
  }
  const inRange = (lo, hi) => (value >= lo && value <= hi ? null
    : refuse(fieldPath, value, `allowed range is [${lo}, ${hi}] (${INVALID_VALUE})`, "GL_INVALID_VALUE"));
  switch (field) {
    case "shininess":
    case "spot_exponent":
      return inRange(0, 128);
    case "spot_cutoff":
      return (value >= 0 && value <= 90) || value === 180 ? null
        : refuse(fieldPath, value, `allowed values are [0, 90] or exactly 180 (${INVALID_VALUE})`, "GL_INVALID_VALUE");
    case "constant_attenuation":
    case "linear_attenuation":
    case "quadratic_attenuation":
      return value >= 0 ? null : refuse(fieldPath, value, `must be >= 0 (${INVALID_VALUE})`, "GL_INVALID_VALUE");
    case "width":
    case "height":
      if (path[0] !== "render") return null;
      return Number.isInteger(value) && value >= 1 && value <= MAX_VIEWPORT ? null
        : refuse(fieldPath, value, `allowed range is [1, ${MAX_VIEWPORT}]`, null, String(value));
    case "fovy":
      return value > 0 && value < 180 ? null : refuse(fieldPath, value, "allowed range is [1e-06, 179.999999]");
    case "near":
    case "far": {
      const cam = scene.camera || {};
      if (cam.projection === "ortho") return null;
      const other = field === "near" ? cam.far : cam.near;
      if (value <= 0) {
        return refuse(["camera", "near"], value, `${cam.projection === "frustum" ? "frustum: needs near > 0, far > 0"
          : "perspective: needs 0 < fovy < 180, aspect > 0, near > 0, far > 0"}, near != far`, "GL_INVALID_VALUE");
      }
      return value === other ? refuse(fieldPath, value, "needs near != far", "GL_INVALID_VALUE") : null;
    }
    default:
      if (path[0] === "objects" && path[2] === "mesh_options" && /subdivisions|stacks|slices|segments/.test(field)) {
        return Number.isInteger(value) && value >= 1 ? null
          : refuse(fieldPath, value, "an integer (see the mesh's allowed range)", null, String(value));
      }
      return null;
  }
}

// The GL call a value belongs to, for the refusal's first words.
export function glCallFor(path) {
  const [field] = fieldOf(path);
  if (path[0] === "lights") {
    const gl = `GL_LIGHT${path[1]}`;
    return `${["position", "ambient", "diffuse", "specular", "spot_direction"].includes(field) ? "glLightfv" : "glLightf"}`
      + `(${gl}, GL_${field.toUpperCase()}, …)`;
  }
  if (path[0] === "objects" && (path[2] === "material" || path[2] === "back_material")) {
    return `${field === "shininess" ? "glMaterialf" : "glMaterialfv"}(…, GL_${field.toUpperCase()}, …)`;
  }
  if (path[0] === "light_model") return "glLightModelfv(GL_LIGHT_MODEL_AMBIENT, …)";
  if (path[0] === "camera") return ["eye", "center", "up"].includes(field) ? "gluLookAt(…)" : "the projection";
  return pathText(path);
}
