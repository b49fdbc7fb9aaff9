// identity probe, shader a (framework/core/tests/executable_identity_test.cpp)
vec3 prt_shade_diffuse(uint vertex, uint coeffs) { return vec3(0.0); }
