#version 330 core
// G-buffer pass: world-space normal and position for the fragment shader.
uniform mat4 ModelToWorldMatrix;
uniform mat4 CameraMatrix;
uniform mat4 ProjectionMatrix;

layout(location = 0) in vec3 vPosition;
layout(location = 1) in vec3 vNormal;

out vec3 position_world;
out vec3 normal_world;

void main()
{
    vec4 world = ModelToWorldMatrix * vec4(vPosition, 1.0);
    position_world = world.xyz;
    normal_world = mat3(ModelToWorldMatrix) * vNormal;
    gl_Position = ProjectionMatrix * CameraMatrix * world;
}
