#version 330 core
// Wood grain (lecture slide 44): g = a * perlin(x, y, z); grain = g - int(g).
// Rings around the y axis (RingFrequency) make it read as a log; RingFrequency = 0 is the
// slide's formula alone.
#include <shaderworks/noise/perlin_noise.glsl>
#include <shaderworks/lighting/lighting_model.glsl>

uniform vec3 LightPos;
uniform vec3 CameraPosition;
uniform float Amplitude;        // @ui min=0 max=40 step=0.5 default=1.2 label="a"
uniform float NoiseFrequency;   // @ui min=0.1 max=8 step=0.1 default=1.5
uniform float RingFrequency;    // @ui min=0 max=30 step=0.5 default=9
uniform vec3 LightWood;         // @ui color default=#d9a66b
uniform vec3 DarkWood;          // @ui color default=#8a5a2b

in vec3 position_model;
in vec3 position_world;
in vec3 normal_world;
out vec4 fragColor;

vec3 wood(vec3 p)
{
    // stretched along y (the trunk): grain runs with the wood
    float g = Amplitude * perlin_noise(NoiseFrequency * p * vec3(1.0, 0.15, 1.0), 11u)
            + RingFrequency * length(p.xz);
    float grain = g - float(int(g));                  // the slide's g - int(g)
    grain = abs(grain);                               // int() truncates: keep [0, 1) for g < 0
    return mix(LightWood, DarkWood, smoothstep(0.55, 0.95, grain));
}

void main()
{
    vec3 albedo = wood(position_model);
#ifdef ALBEDO_ONLY
    fragColor = vec4(albedo, 1.0);
#else
    vec3 n = normalize(normal_world);
    vec3 l = normalize(LightPos - position_world);
    vec3 v = normalize(CameraPosition - position_world);
    fragColor = vec4(albedo, 1.0) * lightingModel(n, l, v, 16.0);
#endif
}
