#version 300 es
// description: the vertex shader of a pass that gives only a GLSL ES 3.x fragment shader.
// OpenGL links ES stages only with stages of the same version: shaderworks replaces the
// #version line above with the fragment shader's (300 es, 310 es or 320 es). Like
// fullscreen.vert, it draws the "quad" mesh over the whole target and passes texture
// coordinates in [0,1]^2 as uv and v_texcoord (outputs the fragment does not read are fine).
layout(location = 0) in vec3 vPosition;
layout(location = 2) in vec2 vTexCoord;
out vec2 uv;
out vec2 v_texcoord;
void main()
{
    uv = vTexCoord;
    v_texcoord = vTexCoord;
    gl_Position = vec4(vPosition.xy, 0.0, 1.0);
}
