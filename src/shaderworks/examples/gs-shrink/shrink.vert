#version 330 core
// Shrinking triangles (slide 79), vertex stage: world-space position for the geometry
// shader, which does the projection itself.
uniform mat4 ModelToWorldMatrix;

layout(location = 0) in vec3 vPosition;

out vec3 vWorld;

void main()
{
    vWorld = (ModelToWorldMatrix * vec4(vPosition, 1.0)).xyz;
    gl_Position = vec4(vWorld, 1.0);
}
