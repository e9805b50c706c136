#version 330 core
// description: one triangle over the whole target, without a vertex buffer: the pass
// that converts a rendered image to yuv420p planes (yuv420p.frag).
void main()
{
    vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
    gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
}
