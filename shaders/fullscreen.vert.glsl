#version 450 core
// One triangle covering the viewport (no vertex buffer): the vertex shader of every screen pass.
out vec2 vUv;

void main() {
    const vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
    vUv = corner;
    gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
}
