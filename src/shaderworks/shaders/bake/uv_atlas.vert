// Light-map bake: draw each triangle at its UV coordinates, carrying its world position
// and normal, so every covered texel of the map learns which surface point it stands for.
#version 450 core

layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aUV;

out vec3 vPosition;
out vec3 vNormal;

void main()
{
    vPosition = aPosition;
    vNormal = aNormal;
    gl_Position = vec4(aUV * 2.0 - 1.0, 0.0, 1.0);
}
