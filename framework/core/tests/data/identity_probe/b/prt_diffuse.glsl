// identity probe, shader b: the same file edited (longer, other text), as a student saves it
vec3 prt_shade_diffuse(uint vertex, uint coeffs) {
  vec3 c = vec3(0.0);
  for (uint k = 0u; k < coeffs; ++k) c += vec3(float(k));
  return c;
}
