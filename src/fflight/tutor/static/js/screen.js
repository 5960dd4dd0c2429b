// The screen view: the scene drawn by WebGL2 with the GLSL ES 3.00 programs fflight.glsl
// generates (POST /api/program), one per object, as the fixed-function program would draw
// it: the scene's viewport size, glClearColor, depth test GL_LESS, glFrontFace,
// glCullFace, flat shading from the last vertex (WebGL's only convention).
// The drawing buffer is kept (preserveDrawingBuffer) and not antialiased, so its pixels
// can be read back and compared with fflight.render.

const ATTRIBUTES = { position: 0, normal: 1, color: 2 };

function decode(b64, Type) {
  const bin = atob(b64);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
  return new Type(bytes.buffer);
}

export class Screen {
  constructor(canvas) {
    this.canvas = canvas;
    const gl = canvas.getContext("webgl2", {
      antialias: false, preserveDrawingBuffer: true, alpha: false, depth: true, stencil: false,
      premultipliedAlpha: false, powerPreference: "default",
    });
    if (!gl) throw new Error("this browser has no WebGL2");
    this.gl = gl;
    this.programs = new Map();     // vertex + fragment source → {program, locations}
    this.meshes = new Map();       // mesh key → {vao, count, bounds, hasColors}
    this.frame = null;             // the last /api/program answer
  }

  static meshKey(name, options) {
    const sorted = Object.keys(options || {}).sort().map((k) => [k, options[k]]);
    return JSON.stringify([name, sorted]);
  }

  hasMesh(key) {
    return this.meshes.has(key);
  }

  forgetMesh(name) {
    for (const key of [...this.meshes.keys()]) {
      if (JSON.parse(key)[0] === name) {
        const m = this.meshes.get(key);
        this.gl.deleteVertexArray(m.vao);
        m.buffers.forEach((b) => this.gl.deleteBuffer(b));
        this.meshes.delete(key);
      }
    }
  }

  // Upload a mesh from POST /api/meshes/data.
  addMesh(key, data) {
    const gl = this.gl;
    const vao = gl.createVertexArray();
    gl.bindVertexArray(vao);
    const buffers = [];
    const attribute = (loc, array, size) => {
      const buf = gl.createBuffer();
      gl.bindBuffer(gl.ARRAY_BUFFER, buf);
      gl.bufferData(gl.ARRAY_BUFFER, array, gl.STATIC_DRAW);
      gl.enableVertexAttribArray(loc);
      gl.vertexAttribPointer(loc, size, gl.FLOAT, false, 0, 0);
      buffers.push(buf);
    };
    const positions = decode(data.positions, Float32Array);
    attribute(ATTRIBUTES.position, positions, 3);
    attribute(ATTRIBUTES.normal, decode(data.normals, Float32Array), 3);
    if (data.colors) attribute(ATTRIBUTES.color, decode(data.colors, Float32Array), 4);
    const ibo = gl.createBuffer();
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, ibo);
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, decode(data.faces, Uint32Array), gl.STATIC_DRAW);
    buffers.push(ibo);
    gl.bindVertexArray(null);
    this.meshes.set(key, { vao, buffers, count: data.n_faces * 3, bounds: data.bounds, hasColors: !!data.colors, positions });
  }

  program(vertex, fragment) {
    const key = vertex + "\u0000" + fragment;
    let p = this.programs.get(key);
    if (p) return p;
    const gl = this.gl;
    const shader = (type, source) => {
      const s = gl.createShader(type);
      gl.shaderSource(s, source);
      gl.compileShader(s);
      if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) {
        throw new Error("the generated shader does not compile: " + gl.getShaderInfoLog(s));
      }
      return s;
    };
    const program = gl.createProgram();
    gl.attachShader(program, shader(gl.VERTEX_SHADER, vertex));
    gl.attachShader(program, shader(gl.FRAGMENT_SHADER, fragment));
    for (const [name, loc] of Object.entries(ATTRIBUTES)) gl.bindAttribLocation(program, loc, name);
    gl.linkProgram(program);
    if (!gl.getProgramParameter(program, gl.LINK_STATUS)) {
      throw new Error("the generated program does not link: " + gl.getProgramInfoLog(program));
    }
    p = { program, locations: new Map() };
    if (this.programs.size > 64) this.programs.clear();
    this.programs.set(key, p);
    return p;
  }

  setUniforms(p, uniforms, types) {
    const gl = this.gl;
    for (const [name, value] of Object.entries(uniforms)) {
      if (!p.locations.has(name)) p.locations.set(name, gl.getUniformLocation(p.program, name));
      const loc = p.locations.get(name);
      if (loc === null) continue;                       // optimised away by the compiler
      const type = types[name];
      if (type === "mat4") gl.uniformMatrix4fv(loc, false, value);
      else if (type === "mat3") gl.uniformMatrix3fv(loc, false, value);
      else if (type === "vec3") gl.uniform3fv(loc, value);
      else if (type === "vec4") gl.uniform4fv(loc, value);
      else gl.uniform1f(loc, value);
    }
  }

  // Draw `frame` (an /api/program answer); `transform(program, index)` may return
  // {uniforms, color} to draw one term (terms.js) instead of the whole colour.
  draw(frame, transform = null) {
    this.frame = frame;
    const gl = this.gl;
    if (this.canvas.width !== frame.width || this.canvas.height !== frame.height) {
      this.canvas.width = frame.width;
      this.canvas.height = frame.height;
    }
    gl.viewport(0, 0, frame.width, frame.height);
    const bg = frame.background;
    gl.clearColor(bg[0], bg[1], bg[2], bg[3]);
    gl.clearDepth(1.0);
    gl.depthMask(true);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    if (frame.depth_test) { gl.enable(gl.DEPTH_TEST); gl.depthFunc(gl.LESS); } else gl.disable(gl.DEPTH_TEST);
    gl.frontFace(frame.front_face === "cw" ? gl.CW : gl.CCW);
    if (frame.cull_face === "none") gl.disable(gl.CULL_FACE);
    else {
      gl.enable(gl.CULL_FACE);
      gl.cullFace({ back: gl.BACK, front: gl.FRONT, front_and_back: gl.FRONT_AND_BACK }[frame.cull_face]);
    }
    gl.disable(gl.BLEND);
    frame.programs.forEach((prog, index) => {
      const mesh = this.meshes.get(Screen.meshKey(prog.mesh, prog.mesh_options));
      if (!mesh || mesh.count === 0) return;
      const p = this.program(prog.vertex, prog.fragment);
      gl.useProgram(p.program);
      const t = transform ? transform(prog, index) : null;
      this.setUniforms(p, t ? t.uniforms : prog.uniforms, prog.uniform_types);
      gl.bindVertexArray(mesh.vao);
      // GL's current colour (1, 1, 1, 1) where the mesh has no vertex colours
      const c = t && t.color ? t.color : [1, 1, 1, 1];
      gl.vertexAttrib4f(ATTRIBUTES.color, c[0], c[1], c[2], c[3]);
      if (mesh.hasColors) {
        if (t && t.color) gl.disableVertexAttribArray(ATTRIBUTES.color);
        else gl.enableVertexAttribArray(ATTRIBUTES.color);
      }
      gl.drawElements(gl.TRIANGLES, mesh.count, gl.UNSIGNED_INT, 0);
      gl.bindVertexArray(null);
    });
    gl.flush();
  }

  // The whole picture, top row first: {width, height, data: Uint8Array RGBA}.
  read() {
    const gl = this.gl, w = this.canvas.width, h = this.canvas.height;
    const raw = new Uint8Array(w * h * 4);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, raw);
    const out = new Uint8Array(w * h * 4);
    for (let y = 0; y < h; y++) out.set(raw.subarray((h - 1 - y) * w * 4, (h - y) * w * 4), y * w * 4);
    return { width: w, height: h, data: out };
  }

  // One pixel (x right, y down from the top-left corner): [r, g, b, a] in 0..255.
  pixel(x, y) {
    const gl = this.gl;
    const px = new Uint8Array(4);
    gl.readPixels(x, this.canvas.height - 1 - y, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
    return Array.from(px);
  }
}
