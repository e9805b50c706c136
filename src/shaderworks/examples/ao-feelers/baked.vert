#version 330 core
// The well block with three bakes in its vertex colour: the accessibility for feeler
// lengths 0.1, 0.3 and 1.0 in red, green and blue.
uniform mat4 ModelToWorldMatrix;
uniform mat4 CameraMatrix;
uniform mat4 ProjectionMatrix;
uniform mat3 ModelNormalMatrix;

layout(location = 0) in vec3 vPosition;
layout(location = 1) in vec3 vNormal;
layout(location = 4) in vec4 vColor;   // (A(0.1), A(0.3), A(1.0), 1)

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
