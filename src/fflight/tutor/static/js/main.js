// The tutor page: wires the model (the scene), the state pane, the screen and world views,
// the term view, the explain panel and the files together.  `window.tutor` exposes the
// pieces to the browser tests.

import { api, firstError } from "./api.js";
import { CallsPane } from "./calls.js";
import { ExplainPanel } from "./explain.js";
import { Files } from "./files.js";
import { Model } from "./model.js";
import { glCallFor } from "./rules.js";
import { Screen } from "./screen.js";
import { termOptions, termUniforms } from "./terms.js";
import { WorldView } from "./world.js";

const $ = (id) => document.getElementById(id);

function message(text, kind = "info") {
  const box = $("message");
  box.textContent = text;
  box.className = "message " + kind;
}

async function start() {
  const [state, presets, meshList] = await Promise.all([api.state(), api.presets(), api.meshes()]);
  if (!state.ok) throw new Error(firstError(state));
  const model = new Model(state.data.scene);
  const initial = model.snapshot();
  let meshes = meshList.data;
  const screen = new Screen($("screen"));
  const world = new WorldView($("world"));
  const panel = new ExplainPanel($("explain"));
  let frame = null;
  let term = "color";
  let lastGood = model.snapshot();

  const app = {
    model, screen, message,
    refreshMeshes: async () => { const r = await api.meshes(); if (r.ok) meshes = r.data; },
  };
  const files = new Files(app);

  const spanFor = (path) => document.querySelector(`.num[data-path='${JSON.stringify(path)}']`);
  const ctx = {
    model, presets: presets.data.presets, meshes: () => meshes,
    uploadMesh: (k) => files.chooseMesh(k),
    refuse(error, path) {
      const gl = error.gl_error ? ` with ${error.gl_error}` : "";
      message(`${glCallFor(path)} refused${gl}: ${error.message}. The state is unchanged, as GL leaves it.`, "error");
      const span = spanFor(path);
      if (span) {
        span.classList.add("refused");
        setTimeout(() => span.classList.remove("refused"), 1500);
      }
    },
    accept(path) {
      const span = spanFor(path);
      if (span) span.classList.remove("refused");
      if ($("message").classList.contains("error")) message("");
    },
    async validateTyped(path, value) {
      const candidate = model.snapshot();
      let node = candidate;
      for (const key of path.slice(0, -1)) node = node[key];
      node[path[path.length - 1]] = value;
      const r = await api.validate(candidate);
      if (r.status === 0 || r.ok) return null;
      const e = (r.data.errors || [])[0];
      return e ? { message: e.message, gl_error: e.gl_error } : null;
    },
  };
  const pane = new CallsPane($("calls"), ctx);

  const termSelect = $("term");
  function buildTerms() {
    const options = termOptions(model.scene);
    if (!options.some((o) => o.id === term)) term = "color";
    termSelect.replaceChildren(...options.map((o) => new Option(o.label, o.id, false, o.id === term)));
  }
  termSelect.addEventListener("change", () => { term = termSelect.value; redraw(); });

  const shadingButtons = [...document.querySelectorAll("[data-shading]")];
  shadingButtons.forEach((b) => b.addEventListener("click", () => model.edit((s) => { s.render.shading = b.dataset.shading; })));
  const syncShading = () => shadingButtons.forEach((b) => b.classList.toggle("active", b.dataset.shading === model.scene.render.shading));

  function redraw() {
    if (!frame) return;
    const scene = lastGood;
    screen.draw(frame, term === "color" ? null : (prog) => termUniforms(term, prog, scene, frame.enabled_lights));
    $("screen-caption").textContent = `${frame.width}×${frame.height}, ${frame.shading} shading`
      + (term === "color" ? "" : ` — term view: ${termSelect.selectedOptions[0]?.textContent || term}`);
  }

  async function ensureMeshes(programs) {
    for (const p of programs) {
      const key = Screen.meshKey(p.mesh, p.mesh_options);
      if (screen.hasMesh(key)) continue;
      const r = await api.meshData(p.mesh, p.mesh_options);
      if (!r.ok) { message(firstError(r), "error"); continue; }
      screen.addMesh(key, r.data);
    }
  }
  const bounds = (obj) => screen.meshes.get(Screen.meshKey(obj.mesh, obj.mesh_options))?.bounds || null;

  // Keep the screen in step with the model: one /api/program at a time, the latest state wins.
  let busy = false, drawn = -1;
  const waiters = [];
  async function pump() {
    if (busy) return;
    busy = true;
    try {
      while (drawn !== model.version) {
        const v = model.version;
        const scene = model.snapshot();
        const r = await api.program(scene, scene.render.shading);
        if (!r.ok) {
          message(`${firstError(r)} — the tutor went back to the last state the server accepted`, "error");
          if (JSON.stringify(scene) === JSON.stringify(lastGood)) { drawn = v; break; }
          if (model.version === v) model.replace(lastGood);
          continue;
        }
        lastGood = scene;
        await ensureMeshes(r.data.programs);
        frame = r.data;
        redraw();
        world.update(scene, bounds);
        drawn = v;
      }
    } catch (e) {
      message(e.message, "error");
      drawn = model.version;
    } finally {
      busy = false;
      waiters.splice(0).forEach((f) => f());
    }
  }
  const settled = () => new Promise((resolve) => {
    if (!busy && drawn === model.version) resolve();
    else { waiters.push(resolve); pump(); }
  });

  let saveTimer = null;
  model.addEventListener("change", (e) => {
    if (e.detail.structural) { pane.build(); buildTerms(); syncShading(); } else pane.refresh();
    if (e.detail.replaced) world.needsFit = true;
    pump();
    clearTimeout(saveTimer);
    saveTimer = setTimeout(() => api.saveState(model.snapshot()), 400);
  });

  // The canvas's content box (inside its border), in CSS pixels.
  const contentBox = (c) => {
    const r = c.getBoundingClientRect();
    return { left: r.left + c.clientLeft, top: r.top + c.clientTop, width: c.clientWidth, height: c.clientHeight };
  };
  $("screen").addEventListener("click", async (e) => {
    const c = $("screen"), box = contentBox(c);
    const x = Math.max(0, Math.min(c.width - 1, Math.floor((e.clientX - box.left) * c.width / box.width)));
    const y = Math.max(0, Math.min(c.height - 1, Math.floor((e.clientY - box.top) * c.height / box.height)));
    await explainAt(x, y);
  });
  async function explainAt(x, y) {
    await settled();
    const c = $("screen"), box = contentBox(c);
    const mark = $("marker");
    mark.style.left = `${c.clientLeft + (x + 0.5) * box.width / c.width}px`;
    mark.style.top = `${c.clientTop + (y + 0.5) * box.height / c.height}px`;
    mark.classList.remove("hidden");
    const rgba = screen.pixel(x, y);
    panel.loading(x, y, rgba);
    const r = await api.explain(lastGood, x, y, lastGood.render.shading);
    if (r.ok) panel.show(x, y, rgba, r.data);
    else panel.error(firstError(r));
  }
  $("reset").addEventListener("click", () => model.replace(initial));
  $("upload-mesh").addEventListener("click", () => files.chooseMesh(0));

  pane.build();
  buildTerms();
  syncShading();
  pump();

  window.tutor = {
    model, screen, files, settled, explainAt,
    setTerm(id) { term = id; termSelect.value = id; redraw(); },
    readPixelsBase64() {
      const { width, height, data } = screen.read();
      let bin = "";
      for (let i = 0; i < data.length; i += 0x8000) bin += String.fromCharCode.apply(null, data.subarray(i, i + 0x8000));
      return { width, height, data: btoa(bin) };
    },
  };
  document.body.dataset.ready = "1";
}

start().catch((e) => {
  message("The tutor could not start: " + e.message, "error");
  throw e;
});
