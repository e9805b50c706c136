#version 330 core
// Ken Perlin's solid marble (1985; lecture slide 43): veins from sin() of a coordinate
// disturbed by turbulence, evaluated at the object-space position (a solid texture).
#include <shaderworks/noise/perlin_noise.glsl>
#include <shaderworks/noise/turbulence.glsl>
#include <shaderworks/lighting/lighting_model.glsl>

uniform vec3 LightPos;
uniform vec3 CameraPosition;
uniform float VeinFrequency;    // @ui min=0.5 max=20 step=0.1 default=4
uniform float Turbulence;       // @ui min=0 max=12 step=0.1 default=8
uniform float NoiseScale;       // @ui min=0.2 max=8 step=0.1 default=2
uniform vec3 StoneColor;        // @ui color default=#f0ece4
uniform vec3 VeinColor;         // @ui color default=#3d4a5c

in vec3 position_model;
in vec3 position_world;
in vec3 normal_world;
out vec4 fragColor;

vec3 marble(vec3 p)
{
    float t = turbulence(NoiseScale * p, 6, 2.0, 0.5, 3u);
    float wave = abs(sin(VeinFrequency * p.y * 3.14159 + Turbulence * t));
    float vein = 1.0 - smoothstep(0.0, 0.3, wave);   // thin veins where the sine crosses 0
    return mix(StoneColor, VeinColor, 0.85 * vein);
}

void main()
{
    vec3 albedo = marble(position_model);
#ifdef ALBEDO_ONLY
    fragColor = vec4(albedo, 1.0);
#else
    vec3 n = normalize(normal_world);
    vec3 l = normalize(LightPos - position_world);
    vec3 v = normalize(CameraPosition - position_world);
    fragColor = vec4(albedo, 1.0) * lightingModel(n, l, v, 40.0);
#endif
}
