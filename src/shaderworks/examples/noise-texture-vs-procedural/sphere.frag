#version 330 core
// Lecture slide 17: why we don't just use a noise texture. Left: the noise stored in a
// small 3D texture (16^3 samples over one period of 8 lattice cells) and read back with trilinear
// filtering: the linear interpolation shows as creases and diamond-shaped artifacts.
// Right: the same noise evaluated procedurally, smooth everywhere.
#include <shaderworks/noise/perlin_noise_periodic.glsl>
#include <shaderworks/lighting/lighting_model.glsl>

uniform sampler3D NoiseVolume;
uniform bool UseTexture;
uniform float Frequency;        // @ui min=1 max=16 step=0.5 default=4
uniform vec3 LightPos;
uniform vec3 CameraPosition;

in vec3 position_model;
in vec3 position_world;
in vec3 normal_world;
out vec4 fragColor;

void main()
{
    vec3 p = Frequency * position_model;
    // texel centres sit at (i + 0.5) * 8 / 16 in lattice units: one period (8) per texture
    float v = UseTexture ? texture(NoiseVolume, p / 8.0).r
                         : perlin_noise_periodic(p, ivec3(8), 9u);
    vec3 albedo = vec3(0.5 + 0.5 * v / 0.75);
    vec3 n = normalize(normal_world);
    fragColor = vec4(albedo, 1.0)
              * lightingModel(n, normalize(LightPos - position_world),
                              normalize(CameraPosition - position_world), 20.0);
}
