#version 330 core
// The colour the geometry shader gave each corner (gl_Color in the legacy form).
in vec4 gColor;
out vec4 fragColor;

void main()
{
    fragColor = gColor;
}
