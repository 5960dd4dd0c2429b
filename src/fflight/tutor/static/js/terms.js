// The term view: one term of the equation across the image, drawn by the same generated
// program with its uniforms changed — nothing else.  Every light × material product is
// zeroed except the one term's; a factor (att_i, spot_i, n ⊙ VP_pli, f_i·(n ⊙ ĥ_i)^s_rm)
// is shown by setting its term's product to (1, 1, 1) and making the other factors 1:
// k = (1, 0, 0) gives att_i = 1, cos(c_rli) = −2 with s_rli = 0 gives spot_i = 1.
//
//   c = e_cm + a_cm*a_cs + Σ_i att_i · spot_i · [ a_cm*a_cli + (n ⊙ VP_pli)·d_cm*d_cli
//                                                 + f_i·(n ⊙ ĥ_i)^s_rm·s_cm*s_cli ]
//
// Values are clamped to [0, 1] as the colour is (att_i > 1 shows white).  Under smooth
// shading a term is evaluated per vertex and interpolated, exactly as the colour is.

const LETTER = { ambient: "a", diffuse: "d", specular: "s" };
const FACTOR_SLOT = { att: "ambient", spot: "ambient", n_dot_VP: "diffuse", spec: "specular" };

// [{id, label}] for the scene's enabled lights (scene indices).
export function termOptions(scene) {
  const out = [{ id: "color", label: "the whole colour" },
    { id: "e_cm", label: "e_cm — emission" }, { id: "a_cm_a_cs", label: "a_cm·a_cs — scene ambient" }];
  scene.lights.forEach((light, i) => {
    if (light.enabled === false) return;
    const L = `GL_LIGHT${i}`;
    out.push(
      { id: `${i}.ambient`, label: `${L}: ambient  att·spot·a_cm·a_cli` },
      { id: `${i}.diffuse`, label: `${L}: diffuse  att·spot·(n⊙VP)·d_cm·d_cli` },
      { id: `${i}.specular`, label: `${L}: specular  att·spot·f·(n⊙ĥ)^s·s_cm·s_cli` },
      { id: `${i}.att`, label: `${L}: att_${i}, the attenuation` },
      { id: `${i}.spot`, label: `${L}: spot_${i}, the spot factor` },
      { id: `${i}.n_dot_VP`, label: `${L}: n ⊙ VP_pl${i}` },
      { id: `${i}.spec`, label: `${L}: f·(n ⊙ ĥ)^s_rm, the specular factor` },
    );
  });
  return out;
}

const rgb = (c) => [c[0], c[1], c[2]];
const times = (a, b) => [a[0] * b[0], a[1] * b[1], a[2] * b[2]];
const ZERO = [0, 0, 0];
const ONE = [1, 1, 1];
const isColourUniform = (name) => /^(front|back)_(base|acm_acs|e_cm)$/.test(name) || name === "a_cs"
  || /^light\d+_((front|back)_)?[ads](cm_[ads])?_?cli$/.test(name);

// {uniforms, color} drawing `term` with program `prog` of an /api/program answer, or null
// for the whole colour.
export function termUniforms(term, prog, scene, enabledLights) {
  if (!term || term === "color") return null;
  const u = { ...prog.uniforms };
  for (const name of Object.keys(u)) if (isColourUniform(name)) u[name] = ZERO;
  const obj = scene.objects[prog.object];
  const materials = { front: obj.material, back: obj.back_material || obj.material };
  const a_cs = rgb(scene.light_model.ambient);
  const has = (name) => name in prog.uniforms;
  const keep = (name) => { if (has(name)) u[name] = prog.uniforms[name]; };
  // colour material "emission": the vertex colour is e_cm; hide it unless e_cm is the term
  const emissionFromColour = has("front_acm_acs") || has("back_acm_acs");
  let color = emissionFromColour && term !== "e_cm" ? [0, 0, 0, 1] : null;

  if (term === "e_cm" || term === "a_cm_a_cs") {
    for (const face of ["front", "back"]) {
      const m = materials[face];
      if (has(`${face}_base`)) u[`${face}_base`] = term === "e_cm" ? rgb(m.emission) : times(rgb(m.ambient), a_cs);
      if (term === "e_cm") keep(`${face}_e_cm`);
      else keep(`${face}_acm_acs`);
    }
    if (term === "a_cm_a_cs") keep("a_cs");
    return { uniforms: u, color };
  }
  const [light, part] = term.split(".");
  const e = enabledLights.indexOf(Number(light));
  if (e < 0) return { uniforms: u, color };
  if (part in LETTER) {
    const x = LETTER[part];
    for (const face of ["front", "back"]) keep(`light${e}_${face}_${x}cm_${x}cli`);
    keep(`light${e}_${x}_cli`);
    return { uniforms: u, color };
  }
  const x = LETTER[FACTOR_SLOT[part]];
  for (const name of [`light${e}_front_${x}cm_${x}cli`, `light${e}_back_${x}cm_${x}cli`, `light${e}_${x}_cli`]) {
    if (has(name)) u[name] = ONE;
  }
  if (part !== "att" && has(`light${e}_k`)) u[`light${e}_k`] = [1, 0, 0];
  if (part !== "spot" && has(`light${e}_cos_c_rli`)) {
    u[`light${e}_cos_c_rli`] = -2;
    u[`light${e}_s_rli`] = 0;
  }
  if (has(`light${e}_${x}_cli`)) color = [1, 1, 1, 1];       // colour material: the factor alone
  return { uniforms: u, color };
}
