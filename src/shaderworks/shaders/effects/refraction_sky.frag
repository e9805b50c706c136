#version 330 core
// description: the background of the refraction examples: each pixel's camera ray looked up
//   in the environment cube map, so that the glass sits in the world it refracts. Writes the
//   glass pass's other outputs too (Exit: the ray itself, w = 0; Info: 0 = no object).
#include <shaderworks/effects/refraction_camera_ray.glsl>
in vec2 uv;
uniform samplerCube Environment;
uniform mat4 InverseProjectionMatrix;
uniform mat4 CameraToWorldMatrix;
layout(location = 0) out vec4 Color;
layout(location = 1) out vec4 Exit;
layout(location = 2) out vec4 Info;
void main()
{
    vec3 ray = mat3(CameraToWorldMatrix) * refraction_camera_ray(InverseProjectionMatrix, uv);
    Color = vec4(texture(Environment, ray).rgb, 1.0);
    Exit = vec4(ray, 0.0);
    Info = vec4(0.0);
}
