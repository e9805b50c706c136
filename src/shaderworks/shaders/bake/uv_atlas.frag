// Light-map bake: position and normal per texel. Drawn with additive blending and w = 1,
// so w counts the triangles covering the texel: more than 1 means overlapping UVs.
#version 450 core

in vec3 vPosition;
in vec3 vNormal;

layout(location = 0) out vec4 outPosition;
layout(location = 1) out vec4 outNormal;

void main()
{
    outPosition = vec4(vPosition, 1.0);
    outNormal = vec4(vNormal, 1.0);
}
