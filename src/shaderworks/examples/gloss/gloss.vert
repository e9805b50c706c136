#version 330 core
// Phong lighting per fragment, with texture coordinates for the gloss map (slide 7).
uniform mat4 ModelToWorldMatrix;
uniform mat4 CameraMatrix;
uniform mat4 ProjectionMatrix;
uniform mat3 ModelNormalMatrix;

layout(location = 0) in vec3 vPosition;
layout(location = 1) in vec3 vNormal;
layout(location = 2) in vec2 vTexCoord;

out vec3 position_world;
out vec3 normal_world;
out vec2 uv;

void main()
{
    vec4 world = ModelToWorldMatrix * vec4(vPosition, 1.0);
    position_world = world.xyz;
    normal_world = ModelNormalMatrix * vNormal;
    uv = vTexCoord;
    gl_Position = ProjectionMatrix * CameraMatrix * world;
}
