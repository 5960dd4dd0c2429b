// The tutor's JSON API (fflight/tutor/api.py), one function per endpoint.
// Every call resolves to {ok, status, data}; data.errors holds fflight's errors when !ok.

async function call(method, path, body, contentType = "application/json") {
  const init = { method, headers: {} };
  if (body !== undefined) {
    init.headers["Content-Type"] = contentType;
    init.body = contentType === "application/json" ? JSON.stringify(body) : body;
  }
  let response;
  try {
    response = await fetch("/api" + path, init);
  } catch (e) {
    return { ok: false, status: 0, data: { errors: [{ message: "the tutor's server cannot be reached: " + e.message }] } };
  }
  const type = response.headers.get("Content-Type") || "";
  if (type.startsWith("image/")) {
    return { ok: response.ok, status: response.status, data: await response.blob() };
  }
  let data;
  try {
    data = await response.json();
  } catch (e) {
    data = { errors: [{ message: `the server answered ${response.status} without JSON` }] };
  }
  return { ok: response.ok && data.ok !== false, status: response.status, data };
}

export const api = {
  state: () => call("GET", "/state"),
  saveState: (scene) => call("PUT", "/state", { scene }),
  validate: (scene) => call("POST", "/validate", { scene }),
  program: (scene, shading) => call("POST", "/program", { scene, shading }),
  explain: (scene, x, y, shading) => call("POST", "/explain", { scene, x, y, shading }),
  render: (scene, shading) => call("POST", "/render", { scene, shading }),
  importScene: (text, filename) => call("POST", "/import", { text, filename }),
  exportScene: (scene) => call("POST", "/export", { scene }),
  presets: () => call("GET", "/presets"),
  meshes: () => call("GET", "/meshes"),
  meshData: (mesh, mesh_options) => call("POST", "/meshes/data", { mesh, mesh_options }),
  uploadMesh: (filename, bytes) =>
    call("POST", "/meshes/upload?filename=" + encodeURIComponent(filename), bytes, "application/octet-stream"),
};

// The first error of an API answer, as one line of text.
export function firstError(result) {
  const errors = (result.data && result.data.errors) || [];
  return errors.length ? errors[0].message : `request failed (${result.status})`;
}
