#version 330 core
// Slide 78 in modern GLSL, vertex stage: pass the point through (clip space).
uniform mat4 ModelViewProjectionMatrix;

layout(location = 0) in vec3 vPosition;

void main()
{
    gl_Position = ModelViewProjectionMatrix * vec4(vPosition, 1.0);
}
