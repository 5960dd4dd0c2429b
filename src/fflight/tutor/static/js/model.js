// The scene being edited: a complete format-1 scene document (as GET /api/state gives it),
// changed only through set / replace / the light and object helpers, each of which checks
// the value as GL would (rules.js) and tells listeners ("change", with {structural}).

import { check } from "./rules.js";

const clone = (x) => JSON.parse(JSON.stringify(x));

// GL's initial values of a light (lighting-equation.md), with the tutor's colour for new ones.
export function newLight(index) {
  const c = index === 0 ? [1, 1, 1, 1] : [0.6, 0.6, 0.6, 1];
  const corners = [[2, 2, 2, 1], [-2, 2, 2, 1], [0, 3, -2, 1], [2, -1, 3, 1]];
  return {
    enabled: true, space: "world", position: index === 0 ? [0, 0, 1, 0] : corners[(index - 1) % corners.length],
    ambient: [0, 0, 0, 1], diffuse: c, specular: c, spot_direction: [0, 0, -1], spot_exponent: 0,
    spot_cutoff: 180, constant_attenuation: 1, linear_attenuation: 0, quadratic_attenuation: 0,
  };
}

export class Model extends EventTarget {
  constructor(scene) {
    super();
    this.scene = clone(scene);
    this.version = 0;
  }

  get(path) {
    let node = this.scene;
    for (const key of path) node = node == null ? undefined : node[key];
    return node;
  }

  // Check `value` for `path`; on success store it and return null, else return GL's refusal
  // and leave the state as it was (as GL does).
  set(path, value) {
    const error = check(path, value, this.scene);
    if (error) return error;
    let node = this.scene;
    for (const key of path.slice(0, -1)) node = node[key];
    const last = path[path.length - 1];
    if (JSON.stringify(node[last]) === JSON.stringify(value)) return null;
    node[last] = value;
    this.changed(false);
    return null;
  }

  // A change of structure (lights, objects, meshes, modes) that the pane redraws for.
  edit(fn) {
    fn(this.scene);
    this.changed(true);
  }

  replace(scene) {
    this.scene = clone(scene);
    this.changed(true, true);
  }

  changed(structural, replaced = false) {
    this.version += 1;
    this.dispatchEvent(new CustomEvent("change", { detail: { structural, replaced, version: this.version } }));
  }

  snapshot() {
    return clone(this.scene);
  }

  addLight() {
    this.edit((s) => s.lights.push(newLight(s.lights.length)));
  }

  removeLight(i) {
    this.edit((s) => s.lights.splice(i, 1));
  }

  setMaterial(k, face, material) {
    this.edit((s) => { s.objects[k][face] = clone(material); });
  }
}
