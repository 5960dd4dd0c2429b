// The state pane's blocks for one light (glLightfv / glLightf) and one object (its transform,
// glMaterialfv / glMaterialf, glColorMaterial and its mesh).

import { button, comment, el, en, fn, line, token } from "./dom.js";

const GL_NAMES = { ambient: "GL_AMBIENT", diffuse: "GL_DIFFUSE", specular: "GL_SPECULAR", emission: "GL_EMISSION" };

export function lightBlock(pane, i) {
  const { model } = pane.ctx;
  const light = model.scene.lights[i];
  const gl = `GL_LIGHT${i}`;
  const box = el("div", "block light" + (light.enabled ? "" : " off"));
  box.dataset.light = i;
  const kind = () => {
    const l = model.scene.lights[i];
    return l ? `/* ${gl}: ${l.position[3] === 0 ? "directional" : "positional"}${l.spot_cutoff !== 180 ? ", spot" : ""} */` : "";
  };
  const toggle = token(light.enabled ? "glEnable" : "glDisable",
    () => model.edit((s) => { s.lights[i].enabled = !light.enabled; }), "switch the light on or off");
  toggle.dataset.role = "light-enable";
  const space = token(light.space === "eye" ? "eye space" : "world space",
    () => model.edit((s) => { s.lights[i].space = light.space === "eye" ? "world" : "eye"; }),
    "world: placed by gluLookAt's view matrix; eye: specified under the identity");
  const remove = button("remove", () => model.removeLight(i), `remove ${gl} (the later lights move down one)`, "btn small");
  remove.dataset.role = "light-remove";
  box.append(line(pane.liveText(kind, "comment"), " ", space, " ", remove));
  box.append(line(toggle, "(", en(gl), ");"));
  const fv = (pname, key, n, step) => {
    const l = line(fn("glLightfv"), "(", en(gl), ", ", en(pname), ", ", ...pane.vec(["lights", i, key], n, step), ");");
    l.dataset.field = key;
    return l;
  };
  const f = (pname, key, step) => {
    const l = line(fn("glLightf"), "(", en(gl), ", ", en(pname), ", ", pane.num(["lights", i, key], step), ");");
    l.dataset.field = key;
    return l;
  };
  box.append(fv("GL_POSITION", "position", 4, 0.02));
  box.append(fv("GL_AMBIENT", "ambient", 4, 0.005));
  box.append(fv("GL_DIFFUSE", "diffuse", 4, 0.005));
  box.append(fv("GL_SPECULAR", "specular", 4, 0.005));
  box.append(fv("GL_SPOT_DIRECTION", "spot_direction", 3, 0.01));
  box.append(f("GL_SPOT_EXPONENT", "spot_exponent", 0.25));
  box.append(f("GL_SPOT_CUTOFF", "spot_cutoff", 0.25));
  box.append(f("GL_CONSTANT_ATTENUATION", "constant_attenuation", 0.005));
  box.append(f("GL_LINEAR_ATTENUATION", "linear_attenuation", 0.005));
  box.append(f("GL_QUADRATIC_ATTENUATION", "quadratic_attenuation", 0.002));
  return box;
}

function presetSelect(pane, k, face) {
  const { model, presets } = pane.ctx;
  const sel = el("select", "preset");
  sel.title = "a classic material";
  sel.dataset.role = `preset-${face}`;
  const current = JSON.stringify(model.scene.objects[k][face]);
  sel.append(new Option("preset…", ""));
  for (const [name, m] of Object.entries(presets)) sel.append(new Option(name, name, false, JSON.stringify(m) === current));
  sel.addEventListener("change", () => {
    if (sel.value) model.setMaterial(k, face, presets[sel.value]);
  });
  return sel;
}

function meshSelect(pane, k) {
  const { model } = pane.ctx;
  const obj = model.scene.objects[k];
  const meshes = pane.ctx.meshes();
  const sel = el("select", "mesh");
  sel.dataset.role = "mesh";
  const names = [...Object.keys(meshes.builtin), ...meshes.uploaded];
  if (!names.includes(obj.mesh)) names.push(obj.mesh);
  for (const name of names) sel.append(new Option(name, name, false, name === obj.mesh));
  sel.append(new Option("upload a mesh file…", "\u0000upload"));
  sel.addEventListener("change", () => {
    if (sel.value === "\u0000upload") {
      sel.value = obj.mesh;
      pane.ctx.uploadMesh(k);
    } else {
      model.edit((s) => { s.objects[k].mesh = sel.value; s.objects[k].mesh_options = {}; });
    }
  });
  return sel;
}

function materialLines(pane, box, k, key, face) {
  const m = pane.ctx.model.scene.objects[k][key];
  for (const colour of ["ambient", "diffuse", "specular", "emission"]) {
    const l = line(fn("glMaterialfv"), "(", en(face), ", ", en(GL_NAMES[colour]), ", ",
      ...pane.vec(["objects", k, key, colour], 4, 0.005), ");");
    l.dataset.field = `${key}.${colour}`;
    box.append(l);
  }
  const l = line(fn("glMaterialf"), "(", en(face), ", ", en("GL_SHININESS"), ", ", pane.num(["objects", k, key, "shininess"], 0.25), ");");
  l.dataset.field = `${key}.shininess`;
  box.append(l);
  return m;
}

export function objectBlock(pane, k) {
  const { model } = pane.ctx;
  const obj = model.scene.objects[k];
  const box = el("div", "block object");
  box.dataset.object = k;
  const back = obj.back_material != null;
  const remove = button("remove", () => model.edit((s) => { s.objects.splice(k, 1); }), `remove object ${k}`, "btn small");
  remove.dataset.role = "object-remove";
  box.append(line(comment(`object ${k}`), " mesh ", meshSelect(pane, k), " ", presetSelect(pane, k, "material"), " ", remove));
  box.append(line(fn("glPushMatrix"), "();"));
  obj.transform.forEach((op, j) => {
    const [kind, args] = Object.entries(op)[0];
    const name = { translate: "glTranslatef", rotate: "glRotatef", scale: "glScalef" }[kind];
    box.append(line(fn(name), "(", ...args.flatMap((_, i) =>
      [pane.num(["objects", k, "transform", j, kind, i], kind === "rotate" && i === 0 ? 0.5 : 0.01), i < args.length - 1 ? ", " : ""]), ");"));
  });
  const cm = obj.color_material;
  if (cm) {
    const faces = ["front", "back", "front_and_back"];
    const modes = ["ambient_and_diffuse", "ambient", "diffuse", "specular", "emission"];
    const next = (list, v) => list[(list.indexOf(v) + 1) % list.length];
    box.append(line(fn("glColorMaterial"), "(",
      token("GL_" + cm.face.toUpperCase(), () => model.edit((s) => { s.objects[k].color_material.face = next(faces, cm.face); })), ", ",
      token("GL_" + cm.mode.toUpperCase(), () => model.edit((s) => { s.objects[k].color_material.mode = next(modes, cm.mode); })), ");"));
    box.append(line(fn("glEnable"), "(", en("GL_COLOR_MATERIAL"), ");  ",
      button("remove", () => model.edit((s) => { delete s.objects[k].color_material; }), "glDisable(GL_COLOR_MATERIAL)", "btn small"),
      comment("the vertex colour (white where the mesh has none) stands in")));
  }
  materialLines(pane, box, k, "material", back ? "GL_FRONT" : "GL_FRONT_AND_BACK");
  if (back) {
    box.append(line(comment("the back material, for two-sided lighting"), " ", presetSelect(pane, k, "back_material"), " ",
      button("remove", () => model.edit((s) => { delete s.objects[k].back_material; }), "one material for both faces", "btn small")));
    materialLines(pane, box, k, "back_material", "GL_BACK");
  }
  const options = Object.entries(obj.mesh_options || {});
  const opts = options.length ? [comment("mesh options:"), ...options.flatMap(([name, v]) =>
    [` ${name} = `, pane.num(["objects", k, "mesh_options", name], Number.isInteger(v) ? 1 : 0.01, Number.isInteger(v))])] : [];
  box.append(line(fn("draw_mesh"), `(${k}, ${JSON.stringify(obj.mesh)});  `, ...opts));
  box.append(line(fn("glPopMatrix"), "();"));
  const extras = [];
  if (!back) extras.push(button("+ GL_BACK material", () => model.edit((s) => {
    s.objects[k].back_material = JSON.parse(JSON.stringify(obj.material));
  }), "a different material for back faces (two-sided lighting)", "btn small"));
  if (!cm) extras.push(button("+ glColorMaterial", () => model.edit((s) => {
    s.objects[k].color_material = { face: "front_and_back", mode: "ambient_and_diffuse" };
  }), "the vertex colour stands in for material colours", "btn small"));
  if (extras.length) box.append(line(...extras.flatMap((b) => [b, " "])));
  return box;
}
