// prt_glossy.glsl — Glossy bonus (docs/glossy.md, "Student bonus"): the matrix-vector product of
// glossy PRT, one row at a time. Edit only the body of prt_glossy_apply.
//
// Included by the framework's glossy shading (framework/glossy/shaders/prt_glossy_shade.glsl),
// which provides
//   float prt_glossy_matrix(uint vertex, uint j, uint k)  entry M_jk of the vertex's matrix
//   vec3  prt_light(uint k)                               light coefficient L_k, linear RGB
// and calls prt_glossy_apply for every row j < coeffs. The transferred incident radiance is
// [Sloan02, §6]
//   L'_{j,c} = Σ_{k < coeffs} M_jk · L_{k,c}      for c = R, G, B
// (the same product as glossy_apply in prt/glossy_transfer.cpp). M already holds the
// visibility and the cosine; the framework applies the glossy lobe at the reflected direction.
//
// Student copy, generated from reference/shaders/prt_glossy.glsl by tools/make_assignments.py.
// Edit it: replace the 1 TODO below with your code.

/// Row j of M·L for the first `coeffs` coefficients: L'_j as linear RGB.
vec3 prt_glossy_apply(uint vertex, uint j, uint coeffs) {
  // TODO(prt_glossy_apply): not implemented — see docs/glossy.md#student-bonus
  return vec3(0.0);
  // one loop over k < coeffs; prt_glossy_matrix(vertex, j, k) is a float, prt_light(k) a vec3.
  // the three channels share M_jk — no per-channel matrix.
}
