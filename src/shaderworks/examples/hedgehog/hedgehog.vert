#version 330 core
// Pass 2, vertex stage: world-space position and unit normal (normals move with the
// inverse transpose of the model matrix, so they stay perpendicular under scaling).
uniform mat4 ModelToWorldMatrix;
uniform mat3 ModelNormalMatrix;

layout(location = 0) in vec3 vPosition;
layout(location = 1) in vec3 vNormal;

out vec3 vWorld;
out vec3 vWorldNormal;

void main()
{
    vWorld = (ModelToWorldMatrix * vec4(vPosition, 1.0)).xyz;
    vWorldNormal = normalize(ModelNormalMatrix * vNormal);
    gl_Position = vec4(vWorld, 1.0);
}
