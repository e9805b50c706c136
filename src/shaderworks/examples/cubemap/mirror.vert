#version 330 core
// The mirror sphere: world position and normal for the reflection lookup.
uniform mat4 ModelToWorldMatrix;
uniform mat3 ModelNormalMatrix;
uniform mat4 ViewProjectionMatrix;

layout(location = 0) in vec3 vPosition;
layout(location = 1) in vec3 vNormal;

out vec3 fWorld;
out vec3 fNormal;

void main()
{
    vec4 world = ModelToWorldMatrix * vec4(vPosition, 1.0);
    fWorld = world.xyz;
    fNormal = ModelNormalMatrix * vNormal;
    gl_Position = ViewProjectionMatrix * world;
}
