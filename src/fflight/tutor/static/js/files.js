// Export (the scene as TOML, and its GL calls as a C snippet), import (a scene TOML or JSON),
// and mesh files uploaded for the objects.  The server does the work (api.js); errors are
// shown as fflight words them.

import { api, firstError } from "./api.js";

function download(name, text) {
  const url = URL.createObjectURL(new Blob([text], { type: "text/plain" }));
  const a = document.createElement("a");
  a.href = url;
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

export class Files {
  // app: {model, message(text, kind), refreshMeshes(), screen}
  constructor(app) {
    this.app = app;
    this.dialog = document.getElementById("export-dialog");
    this.text = document.getElementById("export-text");
    this.importDialog = document.getElementById("import-dialog");
    this.importArea = document.getElementById("import-text");
    this.importError = document.getElementById("import-error");
    this.meshInput = document.getElementById("mesh-file");
    this.sceneInput = document.getElementById("scene-file");
    this.current = { name: "scene.toml", text: "" };
    document.getElementById("export-toml").addEventListener("click", () => this.showExport("toml"));
    document.getElementById("export-c").addEventListener("click", () => this.showExport("c"));
    document.getElementById("export-download").addEventListener("click", () => download(this.current.name, this.current.text));
    document.getElementById("export-close").addEventListener("click", () => this.dialog.close());
    document.getElementById("import").addEventListener("click", () => {
      this.importError.textContent = "";
      this.importDialog.showModal();
    });
    document.getElementById("import-cancel").addEventListener("click", () => this.importDialog.close());
    document.getElementById("import-go").addEventListener("click", () => this.importFromDialog());
    this.sceneInput.addEventListener("change", async () => {
      const file = this.sceneInput.files[0];
      if (file) this.importArea.value = await file.text();
      this.sceneInput.value = "";
    });
    this.meshInput.addEventListener("change", () => this.uploadChosen());
  }

  async exportText(kind) {
    const r = await api.exportScene(this.app.model.snapshot());
    if (!r.ok) throw new Error(firstError(r));
    return kind === "c" ? r.data.c : r.data.toml;
  }

  async showExport(kind) {
    try {
      const text = await this.exportText(kind);
      this.current = { name: kind === "c" ? "scene_gl.c" : "scene.toml", text };
      this.text.value = text;
      document.getElementById("export-title").textContent = kind === "c" ? "The GL calls, in C" : "The scene file (TOML)";
      this.dialog.showModal();
    } catch (e) {
      this.app.message(e.message, "error");
    }
  }

  // Import scene text; resolves to null, or the error message.
  async importText(text, filename = "imported.toml") {
    const r = await api.importScene(text, filename);
    if (!r.ok) return firstError(r);
    this.app.model.replace(r.data.scene);
    return null;
  }

  async importFromDialog() {
    const error = await this.importText(this.importArea.value);
    if (error) this.importError.textContent = error;
    else {
      this.importDialog.close();
      this.app.message("scene imported", "ok");
    }
  }

  chooseMesh(objectIndex) {
    this.meshTarget = objectIndex;
    this.meshInput.click();
  }

  async uploadChosen() {
    const file = this.meshInput.files[0];
    this.meshInput.value = "";
    if (!file) return;
    const error = await this.upload(file.name, await file.arrayBuffer(), this.meshTarget);
    if (error) this.app.message(error, "error");
  }

  // Upload mesh bytes and give object `k` the mesh; resolves to null or the error message.
  async upload(filename, bytes, k) {
    const r = await api.uploadMesh(filename, bytes);
    if (!r.ok) return firstError(r);
    this.app.screen.forgetMesh(r.data.name);
    await this.app.refreshMeshes();
    if (k != null && this.app.model.scene.objects[k]) {
      this.app.model.edit((s) => { s.objects[k].mesh = r.data.name; s.objects[k].mesh_options = {}; });
    }
    this.app.message(`${r.data.name}: ${r.data.n_vertices} vertices, ${r.data.n_faces} triangles`, "ok");
    return null;
  }
}
