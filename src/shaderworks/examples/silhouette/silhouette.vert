#version 330 core
// Pass 2, vertex stage: world-space positions; the geometry shader tests and projects.
uniform mat4 ModelToWorldMatrix;

layout(location = 0) in vec3 vPosition;

out vec3 vWorld;

void main()
{
    vWorld = (ModelToWorldMatrix * vec4(vPosition, 1.0)).xyz;
    gl_Position = vec4(vWorld, 1.0);
}
