#version 450
// sky.vert — the background pass: one triangle covering the screen, drawn before the mesh
// with no depth test. Passes the NDC position on; sky.frag turns it into a view ray.
layout(location = 0) out vec2 out_ndc;

void main() {
  // Vertices (-1,-1), (3,-1), (-1,3): the clipped triangle is exactly the viewport.
  vec2 p = vec2(float((gl_VertexIndex << 1) & 2), float(gl_VertexIndex & 2)) * 2.0 - 1.0;
  out_ndc = p;
  gl_Position = vec4(p, 0.0, 1.0);
}
