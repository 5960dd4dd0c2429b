// The world view: the scene seen from outside, on a 2D canvas.  It shows the objects'
// bounding boxes, the camera (gluLookAt's eye, its view direction and its frustum), each
// light — positional ones where they are, directional ones as arrows the way their light
// travels — and every spotlight's cone at its cutoff angle.  Drag to orbit, wheel to zoom.

import * as M from "./mat.js";

const clamp01 = (x) => Math.min(1, Math.max(0, x));
const css = (c, a = 1) => `rgba(${Math.round(clamp01(c[0]) * 255)}, ${Math.round(clamp01(c[1]) * 255)}, ${Math.round(clamp01(c[2]) * 255)}, ${a})`;

export class WorldView {
  constructor(canvas) {
    this.canvas = canvas;
    this.ctx = canvas.getContext("2d");
    this.azimuth = 0.9;
    this.elevation = 0.45;
    this.distance = 16;
    this.scene = null;
    this.bounds = () => null;
    this.needsFit = true;
    let drag = null;
    canvas.addEventListener("pointerdown", (e) => { drag = { x: e.clientX, y: e.clientY }; canvas.setPointerCapture(e.pointerId); });
    canvas.addEventListener("pointermove", (e) => {
      if (!drag) return;
      this.azimuth -= (e.clientX - drag.x) * 0.01;
      this.elevation = Math.max(-1.5, Math.min(1.5, this.elevation + (e.clientY - drag.y) * 0.01));
      drag = { x: e.clientX, y: e.clientY };
      this.draw();
    });
    canvas.addEventListener("pointerup", () => { drag = null; });
    canvas.addEventListener("wheel", (e) => {
      e.preventDefault();
      this.distance = Math.max(2, Math.min(200, this.distance * Math.exp(e.deltaY * 0.001)));
      this.draw();
    }, { passive: false });
  }

  update(scene, bounds) {
    this.scene = scene;
    this.bounds = bounds;
    if (this.needsFit) this.fit();
    this.draw();
  }

  // Zoom so the camera, the positional lights and the objects are all in view.
  fit() {
    const s = this.scene;
    if (!s) return;
    this.needsFit = false;
    const c = s.camera.center;
    let r = Math.hypot(...M.sub(s.camera.eye, c));
    for (const light of s.lights) {
      if (light.space !== "eye" && light.position[3] !== 0) {
        r = Math.max(r, Math.hypot(...M.sub(light.position.slice(0, 3).map((x) => x / light.position[3]), c)));
      }
    }
    for (const obj of s.objects) {
      const b = this.bounds(obj);
      if (!b) continue;
      const m = M.modelMatrix(obj.transform);
      for (let i = 0; i < 8; i++) {
        const p = M.apply(m, [i & 1 ? b[1][0] : b[0][0], i & 2 ? b[1][1] : b[0][1], i & 4 ? b[1][2] : b[0][2], 1]);
        r = Math.max(r, Math.hypot(...M.sub(p.slice(0, 3), c)));
      }
    }
    this.distance = Math.min(200, Math.max(3, 2.3 * r));
  }

  project(p) {
    const q = M.apply(this.viewProj, [p[0], p[1], p[2], 1]);
    if (q[3] <= 1e-6) return null;
    return [(q[0] / q[3] * 0.5 + 0.5) * this.canvas.width, (0.5 - q[1] / q[3] * 0.5) * this.canvas.height];
  }

  segment(a, b, style, width = 1, dash = []) {
    const p = this.project(a), q = this.project(b);
    if (!p || !q) return;
    const g = this.ctx;
    g.strokeStyle = style;
    g.lineWidth = width;
    g.setLineDash(dash);
    g.beginPath();
    g.moveTo(p[0], p[1]);
    g.lineTo(q[0], q[1]);
    g.stroke();
    g.setLineDash([]);
  }

  label(p, text, style) {
    const q = this.project(p);
    if (!q) return;
    this.ctx.fillStyle = style;
    this.ctx.font = "11px ui-monospace, monospace";
    this.ctx.fillText(text, q[0] + 5, q[1] - 5);
  }

  dot(p, fill, r = 5, stroke = "#ddd") {
    const q = this.project(p);
    if (!q) return;
    const g = this.ctx;
    g.beginPath();
    g.arc(q[0], q[1], r, 0, 2 * Math.PI);
    if (fill) { g.fillStyle = fill; g.fill(); }
    g.strokeStyle = stroke;
    g.lineWidth = 1;
    g.stroke();
  }

  draw() {
    const s = this.scene;
    const g = this.ctx, W = this.canvas.width, H = this.canvas.height;
    g.fillStyle = "#15171c";
    g.fillRect(0, 0, W, H);
    if (!s) return;
    const cam = s.camera;
    const target = cam.center;
    const d = this.distance;
    const eye = [target[0] + d * Math.cos(this.elevation) * Math.sin(this.azimuth), target[1] + d * Math.sin(this.elevation),
      target[2] + d * Math.cos(this.elevation) * Math.cos(this.azimuth)];
    this.viewProj = M.multiply(M.perspective(40, W / H, 0.1, 500), M.lookAt(eye, target, [0, 1, 0]) || M.identity());
    // the ground grid and the axes
    for (let i = -5; i <= 5; i++) {
      this.segment([i, 0, -5], [i, 0, 5], "#2a2e36");
      this.segment([-5, 0, i], [5, 0, i], "#2a2e36");
    }
    this.segment([0, 0, 0], [1, 0, 0], "#c44", 2);
    this.segment([0, 0, 0], [0, 1, 0], "#4c4", 2);
    this.segment([0, 0, 0], [0, 0, 1], "#48f", 2);
    s.objects.forEach((obj, k) => this.drawObject(obj, k, s.objects.length <= 3));
    const view = M.lookAt(cam.eye, cam.center, cam.up);
    const toWorld = view ? M.invertRigid(view) : M.identity();
    this.drawCamera(cam, s.render.width / s.render.height);
    s.lights.forEach((light, i) => this.drawLight(light, i, light.space === "eye" ? toWorld : M.identity()));
  }

  drawObject(obj, k, named) {
    const b = this.bounds(obj);
    if (!b) return;
    const m = M.modelMatrix(obj.transform);
    const [lo, hi] = b;
    const corners = [];
    for (let i = 0; i < 8; i++) {
      const c = [i & 1 ? hi[0] : lo[0], i & 2 ? hi[1] : lo[1], i & 4 ? hi[2] : lo[2], 1];
      corners.push(M.apply(m, c).slice(0, 3));
    }
    for (let i = 0; i < 8; i++) for (const bit of [1, 2, 4]) if (!(i & bit)) this.segment(corners[i], corners[i | bit], "#8a8f99");
    const centre = M.apply(m, [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2, 1]).slice(0, 3);
    this.label(centre, named ? `${k}: ${obj.mesh}` : String(k), "#aab");
  }

  drawCamera(cam, aspect) {
    const f = M.normalize(M.sub(cam.center, cam.eye));
    const sdir = M.normalize(M.cross(f, cam.up));
    const u = M.cross(sdir, f);
    const len = Math.min(2, Math.hypot(...M.sub(cam.center, cam.eye)) * 0.4);
    const half = cam.projection === "perspective" ? Math.tan(cam.fovy * Math.PI / 360) : 0.4;
    const c = M.add(cam.eye, M.mulv(f, len));
    const h = M.mulv(u, half * len), w = M.mulv(sdir, half * len * aspect);
    const quad = [M.add(M.add(c, h), w), M.add(M.sub(c, h), w), M.sub(M.sub(c, h), w), M.sub(M.add(c, h), w)];
    quad.forEach((q, i) => {
      this.segment(cam.eye, q, "#e8c15a");
      this.segment(q, quad[(i + 1) % 4], "#e8c15a");
    });
    this.segment(cam.eye, cam.center, "#e8c15a", 1, [4, 4]);
    this.dot(cam.eye, "#e8c15a", 4, "#e8c15a");
    this.label(cam.eye, "eye", "#e8c15a");
  }

  drawLight(light, i, toWorld) {
    const colour = light.enabled ? css(light.diffuse) : null;
    const stroke = light.enabled ? "#eee" : "#666";
    const p = M.apply(toWorld, light.position);
    const dir = M.normalize(M.apply3(toWorld, light.spot_direction));
    const name = `L${i}${light.enabled ? "" : " (off)"}`;
    if (p[3] === 0) {                       // directional: light travels along −P.xyz
      const from = M.normalize(p.slice(0, 3));
      const start = M.add(this.scene.camera.center, M.mulv(from, 6));
      const end = M.add(this.scene.camera.center, M.mulv(from, 3.5));
      this.segment(start, end, stroke, 2);
      const side = M.normalize(M.cross(from, Math.abs(from[1]) < 0.9 ? [0, 1, 0] : [1, 0, 0]));
      const back = M.add(end, M.mulv(from, 0.5));
      this.segment(end, M.add(back, M.mulv(side, 0.25)), stroke, 2);
      this.segment(end, M.sub(back, M.mulv(side, 0.25)), stroke, 2);
      this.dot(start, colour, 4, stroke);
      this.label(start, name + " directional", stroke);
      if (light.spot_cutoff !== 180) this.cone(start, dir, light.spot_cutoff, 1.5, stroke);
      return;
    }
    const pos = [p[0] / p[3], p[1] / p[3], p[2] / p[3]];
    this.dot(pos, colour, 6, stroke);
    this.label(pos, name, stroke);
    if (light.spot_cutoff !== 180) {
      const length = Math.max(1.5, Math.hypot(...M.sub(this.scene.camera.center, pos)));
      this.cone(pos, dir, light.spot_cutoff, length, stroke);
    }
  }

  // The cone of a spotlight: apex, axis, half-angle `cutoff` (degrees), drawn out to `length`.
  cone(apex, axis, cutoff, length, stroke) {
    if (Math.hypot(...axis) === 0) return;
    const c = cutoff * Math.PI / 180;
    const centre = M.add(apex, M.mulv(axis, length * Math.cos(c)));
    const r = length * Math.sin(c);
    const a = M.normalize(M.cross(axis, Math.abs(axis[1]) < 0.9 ? [0, 1, 0] : [1, 0, 0]));
    const b = M.cross(axis, a);
    const ring = [];
    for (let j = 0; j <= 32; j++) {
      const t = (j / 32) * 2 * Math.PI;
      ring.push(M.add(centre, M.add(M.mulv(a, r * Math.cos(t)), M.mulv(b, r * Math.sin(t)))));
    }
    for (let j = 0; j < 32; j++) this.segment(ring[j], ring[j + 1], stroke);
    for (let j = 0; j < 32; j += 8) this.segment(apex, ring[j], stroke);
    this.segment(apex, M.add(apex, M.mulv(axis, length)), stroke, 1, [3, 3]);
  }
}
