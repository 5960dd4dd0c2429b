// Numbers you drag or type.  A span shows a value of the model; dragging it sideways changes
// the value by `step` a pixel (Shift: ×10, Alt: ÷10); a click without a drag turns it into
// a text field (Enter commits, Escape cancels).  Every new value goes through model.set,
// which refuses it as GL would; typed values are also checked by the server first.

import { check } from "./rules.js";

export function fmt(v, integer = false) {
  if (typeof v !== "number") return String(v);
  if (!Number.isFinite(v)) return String(v);
  if (integer) return String(v);
  const r = Math.round(v * 1e4) / 1e4;
  const s = String(r === 0 ? 0 : r);
  return /[.e]/.test(s) ? s : s + ".0";
}

function decimalsOf(step) {
  const s = String(step);
  return s.includes(".") ? s.split(".")[1].length : 0;
}

function parseTyped(text) {
  const t = text.trim().toLowerCase().replace(/f$/, "");
  if (t === "nan") return NaN;
  if (t === "inf" || t === "+inf" || t === "infinity") return Infinity;
  if (t === "-inf" || t === "-infinity") return -Infinity;
  if (t === "" || !/^[-+]?(\d+\.?\d*|\.\d+)(e[-+]?\d+)?$/.test(t)) return undefined;
  return Number(t);
}

// ctx: {model, refuse(error, path), accept(path), validateTyped(path, value) → Promise<error|null>}
export function numberSpan(ctx, path, { step = 0.01, integer = false } = {}) {
  const span = document.createElement("span");
  span.className = "num";
  span.tabIndex = 0;
  span.dataset.path = JSON.stringify(path);
  span.title = "drag sideways, or click to type";
  span.textContent = fmt(ctx.model.get(path), integer);
  const decimals = integer ? 0 : Math.max(decimalsOf(step), 1) + 1;
  let drag = null;

  span.addEventListener("pointerdown", (e) => {
    if (e.button !== 0 || span.classList.contains("editing")) return;
    e.preventDefault();
    span.setPointerCapture(e.pointerId);
    drag = { x0: e.clientX, v0: ctx.model.get(path), moved: false, last: null };
    span.classList.add("dragging");
  });
  span.addEventListener("pointermove", (e) => {
    if (!drag) return;
    const dx = e.clientX - drag.x0;
    if (!drag.moved && Math.abs(dx) < 3) return;
    drag.moved = true;
    const k = e.shiftKey ? 10 : e.altKey ? 0.1 : 1;
    let value = drag.v0 + dx * step * k;
    value = integer ? Math.round(value) : Number(value.toFixed(decimals));
    if (value === drag.last) return;
    drag.last = value;
    const error = ctx.model.set(path, value);
    if (error) ctx.refuse(error, path);
    else ctx.accept(path);
  });
  const end = (e) => {
    if (!drag) return;
    const wasDrag = drag.moved;
    drag = null;
    span.classList.remove("dragging");
    if (span.hasPointerCapture(e.pointerId)) span.releasePointerCapture(e.pointerId);
    if (!wasDrag && e.type === "pointerup") startEdit();
  };
  span.addEventListener("pointerup", end);
  span.addEventListener("pointercancel", end);
  span.addEventListener("keydown", (e) => {
    if (e.target === span && e.key === "Enter") { e.preventDefault(); startEdit(); }
  });

  function startEdit() {
    const input = document.createElement("input");
    input.type = "text";
    input.className = "num-input";
    input.value = fmt(ctx.model.get(path), integer);
    input.size = Math.max(input.value.length, 4);
    span.textContent = "";
    span.classList.add("editing");
    span.appendChild(input);
    input.focus();
    input.select();
    let done = false;
    const finish = async (commit) => {
      if (done) return;
      done = true;
      const text = input.value;
      span.classList.remove("editing");
      span.textContent = fmt(ctx.model.get(path), integer);
      if (!commit) return;
      const value = parseTyped(text);
      if (value === undefined) {
        ctx.refuse({ message: `${JSON.stringify(text)} is not a number`, gl_error: null }, path);
        return;
      }
      if (value === ctx.model.get(path)) return;
      const error = check(path, value, ctx.model.scene) || (await ctx.validateTyped(path, value))
        || ctx.model.set(path, value);
      if (error) ctx.refuse(error, path);
      else ctx.accept(path);
      if (!span.classList.contains("editing")) span.textContent = fmt(ctx.model.get(path), integer);
    };
    input.addEventListener("keydown", (e) => {
      e.stopPropagation();
      if (e.key === "Enter") { e.preventDefault(); finish(true); }
      else if (e.key === "Escape") { e.preventDefault(); finish(false); }
    });
    input.addEventListener("blur", () => finish(true));
  }

  span.refresh = () => {
    if (!span.classList.contains("editing")) span.textContent = fmt(ctx.model.get(path), integer);
  };
  return span;
}
