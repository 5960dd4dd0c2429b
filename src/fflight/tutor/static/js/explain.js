// The explain panel: click a pixel of the screen view and the server says why it has its
// colour — the equation with that pixel's numbers, light by light (POST /api/explain, the
// content of `fflight explain --json`).  The panel shows the pixel's colour as the canvas
// has it and as fflight.render has it, side by side.

import { el } from "./dom.js";

const f4 = (x) => (typeof x === "number" ? x.toFixed(4) : String(x));
const f3 = (x) => (typeof x === "number" ? x.toFixed(3) : String(x));
const vec = (v) => (Array.isArray(v) ? "(" + v.map(f3).join(", ") + ")" : f4(v));
const hex = (c) => "#" + c.slice(0, 3).map((x) => x.toString(16).padStart(2, "0")).join("");

function swatch(rgba8, caption) {
  const box = el("div", "swatch-box");
  const sw = el("span", "swatch");
  sw.style.backgroundColor = hex(rgba8);
  box.append(sw, el("span", "swatch-text", `${caption}: rgb(${rgba8.slice(0, 3).join(", ")})`));
  return box;
}

function row(table, name, value, cls = "") {
  const tr = el("tr", cls);
  tr.append(el("th", "", name), el("td", "", value));
  table.append(tr);
}

export class ExplainPanel {
  constructor(root) {
    this.root = root;
  }

  loading(x, y, canvasRGBA) {
    this.root.classList.remove("hidden");
    this.root.replaceChildren(el("h3", "", `Pixel (${x}, ${y})`), swatch(canvasRGBA, "canvas"), el("p", "muted", "asking the server…"));
  }

  error(message) {
    this.root.append(el("p", "error", message));
  }

  show(x, y, canvasRGBA, answer) {
    const doc = answer.explain || {};
    const color = answer.color || {};
    this.root.classList.remove("hidden");
    const head = el("h3", "", `Pixel (${x}, ${y})`);
    head.dataset.pixel = `${x},${y}`;
    const close = el("button", "btn small close", "×");
    close.type = "button";
    close.title = "close";
    close.addEventListener("click", () => this.root.classList.add("hidden"));
    const colours = el("div", "swatches");
    colours.append(swatch(canvasRGBA, "canvas (WebGL)"));
    if (color.rgba8) colours.append(swatch(color.rgba8, "fflight.render"));
    colours.dataset.canvas = canvasRGBA.join(",");
    colours.dataset.server = (color.rgba8 || []).join(",");
    const parts = [close, head, colours];
    if (doc.background) parts.push(el("p", "how", doc.message || "the background: glClearColor"));
    else if (doc.object !== undefined) parts.push(...this.equation(doc));
    const raw = el("details", "raw");
    raw.append(el("summary", "", "JSON, as fflight explain --json gives it"), el("pre", "", JSON.stringify(doc, null, 2)));
    parts.push(raw);
    this.root.replaceChildren(...parts);
  }

  // The columns the pixel's colour comes from: the triangle's vertices (smooth), its
  // provoking vertex (flat) or the fragment (phong), each with its explanation.
  columns(doc) {
    if (doc.shading === "smooth") {
      return (doc.vertices || []).map((v, j) => ({
        title: v.vertex != null ? `vertex ${v.vertex}` : `clipped ${v.clipped.from.join("–")} t=${f4(v.clipped.t)}`,
        weight: doc.weights[j], ex: v.explanation, primary: v.primary, secondary: v.secondary,
      }));
    }
    if (doc.shading === "flat") return [{ title: `vertex ${doc.provoking_vertex.vertex} (provoking)`, ex: doc.provoking_vertex.explanation }];
    return [{ title: "the fragment", ex: doc.fragment.explanation }];
  }

  equation(doc) {
    const how = {
      smooth: "GL_SMOOTH: the equation at the triangle's three vertices; the pixel mixes their clamped colours "
        + "with its perspective-correct weights.",
      flat: "GL_FLAT: the whole triangle takes the colour of its provoking vertex, the last one.",
      phong: "Per fragment (Phong — not fixed-function GL): the equation at this pixel's interpolated position, "
        + "with the interpolated normal renormalised.",
    }[doc.shading];
    const where = `object ${doc.object} (${doc.mesh}) · triangle ${doc.triangle} · ${doc.face} face`
      + `${doc.front_facing ? "" : " (back-facing)"} · ${doc.shading} shading`;
    const cols = this.columns(doc);
    const t = el("table", "terms");
    const header = el("tr", "head");
    header.append(el("th", "", ""), ...cols.map((c) => el("th", "", c.title + (c.weight !== undefined ? ` · w=${f4(c.weight)}` : ""))));
    t.append(header);
    // a row of one value per column; `always`: also for a clipped vertex (no explanation of its own)
    const add = (name, cell, cls = "", always = false) => {
      const tr = el("tr", cls);
      tr.append(el("th", "", name), ...cols.map((c) => el("td", "", c.ex || always ? cell(c) : "—")));
      t.append(tr);
    };
    add("e_cm", (c) => vec(c.ex.e_cm));
    add("a_cm·a_cs", (c) => vec(c.ex.a_cm_a_cs));
    const ex0 = cols.find((c) => c.ex)?.ex || { lights: [], disabled_lights: [] };
    for (const light of ex0.lights) {
      const i = light.index;
      const L = (c) => c.ex.lights.find((l) => l.index === i);
      const kind = `${light.positional ? "positional" : "directional"}${light.is_spot ? ", spot" : ""}`;
      const tr = el("tr", "light");
      tr.append(el("th", "", `GL_LIGHT${i}`), el("td", "", kind));
      t.append(tr);
      add("  att", (c) => f4(L(c).att), "sub");
      add("  spot", (c) => f4(L(c).spot), "sub");
      add("  n⊙VP", (c) => f4(L(c).n_dot_VP), "sub");
      add("  f·(n⊙ĥ)^s", (c) => f4(L(c).spec), "sub");
      add("  ambient", (c) => vec(L(c).contribution.ambient), "sub");
      add("  diffuse", (c) => vec(L(c).contribution.diffuse), "sub");
      add("  specular", (c) => vec(L(c).contribution.specular), "sub");
      add("  sum", (c) => vec(L(c).total), "sub");
    }
    for (const i of ex0.disabled_lights || []) {
      const tr = el("tr", "light off");
      tr.append(el("th", "", `GL_LIGHT${i}`), el("td", "", "disabled"));
      t.append(tr);
    }
    add("sum (unclamped)", (c) => vec(c.ex.sum), "total");
    add("primary", (c) => vec(c.ex ? c.ex.primary : c.primary), "total", true);
    if (ex0.separate_specular) add("secondary", (c) => vec(c.ex ? c.ex.secondary : c.secondary), "total", true);
    const result = el("table", "terms");
    if (doc.mix) row(result, "Σ w·primary", vec(doc.mix.primary), "total");
    if (doc.mix && ex0.separate_specular) row(result, "Σ w·secondary", vec(doc.mix.secondary), "total");
    row(result, "the pixel's colour", vec(doc.color) + "  → 8-bit " + (doc.rendered_8bit || []).slice(0, 3).join(", "), "total");
    const wrap = el("div", "table-wrap");
    wrap.append(t);
    return [el("p", "how", how), el("p", "where", where),
      el("p", "formula", "c = e_cm + a_cm·a_cs + Σᵢ attᵢ·spotᵢ·[ a_cm·a_cli + (n⊙VP_pli)·d_cm·d_cli + fᵢ·(n⊙ĥᵢ)^s_rm·s_cm·s_cli ]"),
      wrap, result];
  }
}
