// 4×4 matrices as flat column-major Float64Arrays (GL's layout), and the few vector helpers
// the world view needs.  Matrices follow GL and GLU: glTranslate, glRotate, glScale,
// gluLookAt, gluPerspective.

export function identity() {
  const m = new Float64Array(16);
  m[0] = m[5] = m[10] = m[15] = 1;
  return m;
}

export function multiply(a, b) {
  const out = new Float64Array(16);
  for (let c = 0; c < 4; c++) {
    for (let r = 0; r < 4; r++) {
      let s = 0;
      for (let k = 0; k < 4; k++) s += a[k * 4 + r] * b[c * 4 + k];
      out[c * 4 + r] = s;
    }
  }
  return out;
}

export function translate(x, y, z) {
  const m = identity();
  m[12] = x; m[13] = y; m[14] = z;
  return m;
}

export function scale(x, y, z) {
  const m = identity();
  m[0] = x; m[5] = y; m[10] = z;
  return m;
}

export function rotate(angle, x, y, z) {
  const len = Math.hypot(x, y, z);
  if (len === 0) return identity();
  x /= len; y /= len; z /= len;
  const c = Math.cos(angle * Math.PI / 180), s = Math.sin(angle * Math.PI / 180), t = 1 - c;
  const m = identity();
  m[0] = x * x * t + c;     m[4] = x * y * t - z * s; m[8] = x * z * t + y * s;
  m[1] = y * x * t + z * s; m[5] = y * y * t + c;     m[9] = y * z * t - x * s;
  m[2] = x * z * t - y * s; m[6] = y * z * t + x * s; m[10] = z * z * t + c;
  return m;
}

export const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
export const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
export const mulv = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
export const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
export const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
export function normalize(v) {
  const l = Math.hypot(v[0], v[1], v[2]);
  return l > 0 ? [v[0] / l, v[1] / l, v[2] / l] : [0, 0, 0];
}

// gluLookAt(eye, center, up); null where eye = center or up ∥ the view direction.
export function lookAt(eye, center, up) {
  const f = normalize(sub(center, eye));
  const s = normalize(cross(f, up));
  if (Math.hypot(...f) === 0 || Math.hypot(...s) === 0) return null;
  const u = cross(s, f);
  const m = identity();
  m[0] = s[0]; m[4] = s[1]; m[8] = s[2];
  m[1] = u[0]; m[5] = u[1]; m[9] = u[2];
  m[2] = -f[0]; m[6] = -f[1]; m[10] = -f[2];
  return multiply(m, translate(-eye[0], -eye[1], -eye[2]));
}

export function perspective(fovy, aspect, near, far) {
  const f = 1 / Math.tan(fovy * Math.PI / 360);
  const m = new Float64Array(16);
  m[0] = f / aspect; m[5] = f;
  m[10] = (far + near) / (near - far); m[14] = 2 * far * near / (near - far);
  m[11] = -1;
  return m;
}

// The inverse of a rigid view matrix (rotation + translation): its transpose and −Rᵀt.
export function invertRigid(m) {
  const out = identity();
  for (let r = 0; r < 3; r++) for (let c = 0; c < 3; c++) out[c * 4 + r] = m[r * 4 + c];
  const t = [m[12], m[13], m[14]];
  for (let r = 0; r < 3; r++) out[12 + r] = -(out[r] * t[0] + out[4 + r] * t[1] + out[8 + r] * t[2]);
  return out;
}

// M·p for a homogeneous p (length 4) → length 4.
export function apply(m, p) {
  const out = [0, 0, 0, 0];
  for (let r = 0; r < 4; r++) out[r] = m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r] * p[3];
  return out;
}

// The upper-left 3×3 of M times v.
export function apply3(m, v) {
  return [0, 1, 2].map((r) => m[r] * v[0] + m[4 + r] * v[1] + m[8 + r] * v[2]);
}

// The model matrix of an object's transform list (glTranslate · glRotate · glScale, in call order).
export function modelMatrix(transform) {
  let m = identity();
  for (const op of transform || []) {
    const [kind, args] = Object.entries(op)[0];
    const f = { translate, rotate, scale }[kind];
    if (f) m = multiply(m, f(...args));
  }
  return m;
}
