#version 330 core
// A mesh with its ambient occlusion baked into the vertex colour (shaderworks ao-bake):
// the accessibility A arrives as vColor and is interpolated like any attribute.
uniform mat4 ModelToWorldMatrix;
uniform mat4 CameraMatrix;
uniform mat4 ProjectionMatrix;
uniform mat3 ModelNormalMatrix;

layout(location = 0) in vec3 vPosition;
layout(location = 1) in vec3 vNormal;
layout(location = 4) in vec4 vColor;   // (A, A, A, 1) from the bake

out vec3 position_world;
out vec3 normal_world;
out vec4 baked;

void main()
{
    vec4 world = ModelToWorldMatrix * vec4(vPosition, 1.0);
    position_world = world.xyz;
    normal_world = ModelNormalMatrix * vNormal;
    baked = vColor;
    gl_Position = ProjectionMatrix * CameraMatrix * world;
}
