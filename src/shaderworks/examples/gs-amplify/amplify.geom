#version 330 core
// Slide 78 in modern GLSL: one point in, one triangle out. What GL_EXT_geometry_shader4
// set on the host (glProgramParameteri GL_GEOMETRY_INPUT_TYPE / OUTPUT_TYPE /
// VERTICES_OUT, slides 73-76) is now declared by the shader itself:
layout(points) in;
layout(triangle_strip, max_vertices = 3) out;

uniform float Size;   // @ui min=0 max=0.2 step=0.005 default=0.04 label="d (clip units)"

out vec4 gColor;      // was gl_FrontColor

void main()
{
    float d = Size;
    // gl_PositionIn[0] is gl_in[0].gl_Position now
    gl_Position = gl_in[0].gl_Position + vec4(0.0, d, 0.0, 0.0);
    gColor = vec4(1.0, 0.0, 0.0, 1.0);
    EmitVertex();
    gl_Position = gl_in[0].gl_Position + vec4(d, -d, 0.0, 0.0);
    gColor = vec4(0.0, 1.0, 0.0, 1.0);
    EmitVertex();
    gl_Position = gl_in[0].gl_Position + vec4(-d, -d, 0.0, 0.0);
    gColor = vec4(0.0, 0.0, 1.0, 1.0);
    EmitVertex();
    EndPrimitive();
}
