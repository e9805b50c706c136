#version 330 core
// Procedural bump mapping (lecture slide 43): the normal is perturbed by the gradient of
// a noise computed in the fragment shader; the geometry (and so the silhouette) is untouched.
#include <shaderworks/noise/perlin_noise.glsl>
#include <shaderworks/noise/fbm.glsl>
#include <shaderworks/lighting/lighting_model.glsl>

uniform vec3 LightPos;
uniform vec3 CameraPosition;
uniform float BumpStrength;     // @ui min=0 max=2 step=0.01 default=0.35
uniform float BumpFrequency;    // @ui min=0.5 max=30 step=0.5 default=7
uniform vec3 BaseColor;         // @ui color default=#c8b79a

in vec3 position_model;
in vec3 position_world;
in vec3 normal_world;
out vec4 fragColor;

float height(vec3 p) { return fbm(BumpFrequency * p, 4, 2.0, 0.5, 5u); }

void main()
{
    vec3 n = normalize(normal_world);
    // gradient of the height field by central differences in object space
    const float h = 1e-3;
    vec3 p = position_model;
    vec3 grad = vec3(height(p + vec3(h, 0, 0)) - height(p - vec3(h, 0, 0)),
                     height(p + vec3(0, h, 0)) - height(p - vec3(0, h, 0)),
                     height(p + vec3(0, 0, h)) - height(p - vec3(0, 0, h))) / (2.0 * h);
    // only the part of the gradient along the surface tilts the normal
    vec3 tangential = grad - dot(grad, n) * n;
    n = normalize(n - BumpStrength / BumpFrequency * tangential);
    vec3 l = normalize(LightPos - position_world);
    vec3 v = normalize(CameraPosition - position_world);
    fragColor = vec4(BaseColor, 1.0) * lightingModel(n, l, v, 30.0);
}
