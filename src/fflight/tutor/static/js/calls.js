// The state pane: the scene as the calls a fixed-function GL program makes, in the order it
// makes them.  Every number is a draggable, typeable span (numbers.js); GL's enums are
// tokens you click to change; buttons add and remove lights and materials.

import { numberSpan } from "./numbers.js";
import { lightBlock, objectBlock } from "./blocks.js";
import { button, comment, el, en, fn, line, token } from "./dom.js";

const cycle = (values, v) => values[(values.indexOf(v) + 1) % values.length];

export class CallsPane {
  // ctx: {model, refuse, accept, validateTyped, presets, meshes(), uploadMesh(k)}
  constructor(root, ctx) {
    this.root = root;
    this.ctx = ctx;
    this.spans = [];
    this.live = [];
  }

  num(path, step = 0.01, integer = false) {
    const s = numberSpan(this.ctx, path, { step, integer });
    this.spans.push(s);
    return s;
  }

  // {a, b, c, d} of numbers at path[0..n-1]
  vec(path, n, step = 0.01) {
    const out = ["{"];
    for (let i = 0; i < n; i++) out.push(this.num([...path, i], step), i < n - 1 ? ", " : "");
    out.push("}");
    return out;
  }

  // A span whose text is fn(), recomputed whenever the numbers are (a drag changes no structure).
  liveText(fn, cls = "") {
    const span = document.createElement("span");
    if (cls) span.className = cls;
    span.textContent = fn();
    this.live.push(() => { span.textContent = fn(); });
    return span;
  }

  refresh() {
    for (const s of this.spans) s.refresh();
    for (const f of this.live) f();
  }

  build() {
    const { model } = this.ctx;
    const s = model.scene;
    this.spans = [];
    this.live = [];
    const frag = document.createDocumentFragment();
    const edit = (f) => () => model.edit(f);
    const r = s.render, cam = s.camera, lm = s.light_model;

    frag.append(el("div", "section", "// the window and the projection"));
    frag.append(line(fn("glViewport"), "(0, 0, ", this.num(["render", "width"], 1, true), ", ",
      this.num(["render", "height"], 1, true), ");"));
    frag.append(line(fn("glClearColor"), "(", ...[0, 1, 2, 3].flatMap((i) =>
      [this.num(["render", "background", i], 0.005), i < 3 ? ", " : ""]), ");"));
    frag.append(line(fn("glMatrixMode"), "(", en("GL_PROJECTION"), ");"));
    frag.append(line(fn("glLoadIdentity"), "();"));
    const proj = token(cam.projection, edit((sc) => { sc.camera.projection = cycle(["perspective", "frustum", "ortho"], cam.projection); }),
      "the projection: perspective, frustum or ortho");
    if (cam.projection === "perspective") {
      frag.append(line(fn("gluPerspective"), "(", this.num(["camera", "fovy"], 0.25),
        this.liveText(() => `, ${s.render.width}.0 / ${s.render.height}.0, `),
        this.num(["camera", "near"], 0.01), ", ", this.num(["camera", "far"], 0.1), ");  ", proj));
    } else {
      const f = cam.projection === "frustum" ? "glFrustum" : "glOrtho";
      frag.append(line(fn(f), "(", ...["left", "right", "bottom", "top", "near", "far"].flatMap((k, i) =>
        [this.num(["camera", k], 0.01), i < 5 ? ", " : ""]), ");  ", proj));
    }
    frag.append(line(fn("glMatrixMode"), "(", en("GL_MODELVIEW"), ");"));
    frag.append(line(fn("glLoadIdentity"), "();"));

    frag.append(el("div", "section", "// the raster state"));
    frag.append(line(fn("glEnable"), "(", en("GL_LIGHTING"), ");"));
    const shade = token(r.shading === "flat" ? "GL_FLAT" : "GL_SMOOTH",
      edit((sc) => { sc.render.shading = cycle(["smooth", "flat", "phong"], r.shading); }), "GL_SMOOTH → GL_FLAT → per fragment (Phong)");
    shade.dataset.role = "shade-model";
    frag.append(line(fn("glShadeModel"), "(", shade, ");",
      r.shading === "phong" ? ["  ", comment("+ per-fragment (Phong) lighting: not fixed-function GL")] : ""));
    const onOff = (key, name) => line(token(r[key] ? "glEnable" : "glDisable", edit((sc) => { sc.render[key] = !r[key]; })),
      "(", en(name), ");");
    frag.append(onOff("depth_test", "GL_DEPTH_TEST"));
    frag.append(line(fn("glFrontFace"), "(", token(r.front_face === "ccw" ? "GL_CCW" : "GL_CW",
      edit((sc) => { sc.render.front_face = r.front_face === "ccw" ? "cw" : "ccw"; })), ");"));
    const cull = token(r.cull_face === "none" ? "glDisable" : "glEnable",
      edit((sc) => { sc.render.cull_face = r.cull_face === "none" ? "back" : "none"; }));
    frag.append(line(cull, "(", en("GL_CULL_FACE"), ");"));
    if (r.cull_face !== "none") {
      frag.append(line(fn("glCullFace"), "(", token("GL_" + r.cull_face.toUpperCase(),
        edit((sc) => { sc.render.cull_face = cycle(["back", "front", "front_and_back"], r.cull_face); })), ");"));
    }
    frag.append(onOff("normalize", "GL_NORMALIZE"));
    frag.append(onOff("rescale_normal", "GL_RESCALE_NORMAL"));

    frag.append(el("div", "section", "// the light model"));
    frag.append(line(fn("glLightModelfv"), "(", en("GL_LIGHT_MODEL_AMBIENT"), ", ", ...this.vec(["light_model", "ambient"], 4, 0.005), ");"));
    const flag = (key, name) => {
      const t = token(lm[key] ? "GL_TRUE" : "GL_FALSE", edit((sc) => { sc.light_model[key] = !lm[key]; }));
      t.dataset.role = key;
      return line(fn("glLightModeli"), "(", en(name), ", ", t, ");");
    };
    frag.append(flag("local_viewer", "GL_LIGHT_MODEL_LOCAL_VIEWER"));
    frag.append(flag("two_side", "GL_LIGHT_MODEL_TWO_SIDE"));
    const sep = lm.color_control === "separate_specular_color";
    const cc = token(sep ? "GL_SEPARATE_SPECULAR_COLOR" : "GL_SINGLE_COLOR",
      edit((sc) => { sc.light_model.color_control = sep ? "single_color" : "separate_specular_color"; }));
    cc.dataset.role = "color_control";
    frag.append(line(fn("glLightModeli"), "(", en("GL_LIGHT_MODEL_COLOR_CONTROL"), ", ", cc, ");"));

    const eyeLights = s.lights.map((l, i) => [l, i]).filter(([l]) => l.space === "eye");
    const worldLights = s.lights.map((l, i) => [l, i]).filter(([l]) => l.space !== "eye");
    if (eyeLights.length) {
      frag.append(el("div", "section", "// eye-space lights: specified under the identity, before gluLookAt"));
      for (const [, i] of eyeLights) frag.append(lightBlock(this, i));
    }
    frag.append(el("div", "section", "// the camera"));
    frag.append(line(fn("gluLookAt"), "(", ...["eye", "center", "up"].flatMap((k, j) =>
      [0, 1, 2].flatMap((i) => [this.num(["camera", k, i], 0.02), i < 2 || j < 2 ? ", " : ""])), ");"));
    frag.append(el("div", "section", "// world-space lights: after gluLookAt, so the view matrix places them"));
    for (const [, i] of worldLights) frag.append(lightBlock(this, i));
    const add = button(`+ glEnable(GL_LIGHT${s.lights.length})`, () => model.addLight(), "add a light");
    add.dataset.role = "add-light";
    frag.append(line(add));

    frag.append(el("div", "section", "// the objects"));
    s.objects.forEach((_, k) => frag.append(objectBlock(this, k)));
    if (!s.objects.length) frag.append(line(comment("no objects")));
    const addObject = button("+ an object", () => model.edit((sc) => sc.objects.push({
      mesh: "sphere", mesh_options: {}, transform: [{ translate: [0, 0, 0] }],
      material: { ambient: [0.2, 0.2, 0.2, 1], diffuse: [0.8, 0.8, 0.8, 1], specular: [0, 0, 0, 1],
        emission: [0, 0, 0, 1], shininess: 0 },
    })), "a sphere with GL's initial material");
    addObject.dataset.role = "add-object";
    frag.append(line(addObject));
    this.root.replaceChildren(frag);
  }
}
