// Small DOM helpers for the state pane: lines of code, GL names, clickable tokens, buttons.

export function el(tag, cls, text) {
  const e = document.createElement(tag);
  if (cls) e.className = cls;
  if (text !== undefined) e.textContent = text;
  return e;
}

// A line of code: strings become text, nodes stay as they are.
export function line(...parts) {
  const div = el("div", "call");
  for (const p of parts.flat()) div.append(typeof p === "string" ? document.createTextNode(p) : p);
  return div;
}

export const comment = (text) => el("span", "comment", `/* ${text} */`);
export const fn = (name) => el("span", "fn", name);
export const en = (name) => el("span", "enum", name);

// A clickable GL enum / boolean: shows `label`, calls `onClick`.
export function token(label, onClick, title) {
  const t = el("button", "tok", label);
  t.type = "button";
  t.title = title || "click to change";
  t.addEventListener("click", onClick);
  return t;
}

export function button(label, onClick, title, cls = "btn") {
  const b = el("button", cls, label);
  b.type = "button";
  if (title) b.title = title;
  b.addEventListener("click", onClick);
  return b;
}
