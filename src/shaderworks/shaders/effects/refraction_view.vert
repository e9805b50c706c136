#version 330 core
// description: the vertex shader of the refraction passes (slides 59-67): the camera-space
//   position and normal of each vertex, which the depth/normal maps and the search use (the
//   eye sits at the camera-space origin, looking down -z). It uses CameraMatrix, so that the
//   program's ProjectionMatrix is the pure projection (see scene.frame.builtin_value).
layout(location = 0) in vec3 vPosition;
layout(location = 1) in vec3 vNormal;
uniform mat4 ModelToWorldMatrix;
uniform mat3 ModelNormalMatrix;  // world-space normals
uniform mat4 CameraMatrix;       // world to camera space (a rigid motion)
uniform mat4 ProjectionMatrix;
out vec3 viewPosition;
out vec3 viewNormal;
void main()
{
    vec4 p = CameraMatrix * (ModelToWorldMatrix * vec4(vPosition, 1.0));
    viewPosition = p.xyz;
    viewNormal = mat3(CameraMatrix) * (ModelNormalMatrix * vNormal);
    gl_Position = ProjectionMatrix * p;
}
