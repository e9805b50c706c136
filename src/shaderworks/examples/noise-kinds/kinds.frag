#version 330 core
// Value vs gradient (Perlin) vs simplex noise side by side (lecture slides 18-29), each at
// the same frequency. Value noise shows its lattice (blobs aligned with the axes), Perlin
// is smoother, simplex is the most isotropic.
#include <shaderworks/noise/value_noise.glsl>
#include <shaderworks/noise/perlin_noise.glsl>
#include <shaderworks/noise/simplex_noise.glsl>

uniform vec2 Resolution;
uniform float Frequency;        // @ui min=1 max=32 step=0.5 default=6
uniform int Seed;               // @ui min=0 max=100 step=1 default=1

in vec2 uv;
out vec4 fragColor;

void main()
{
    float panel = floor(uv.x * 3.0);                   // 0 value, 1 Perlin, 2 simplex
    vec2 p = vec2(fract(uv.x * 3.0) * Resolution.x / 3.0, uv.y * Resolution.y)
           / Resolution.y * Frequency;
    uint seed = uint(Seed);
    float v = panel < 0.5 ? value_noise(p, seed)
            : panel < 1.5 ? perlin_noise(p, seed)
                          : simplex_noise(p, seed);
    float gap = step(0.004, abs(fract(uv.x * 3.0 + 0.5) - 0.5) / 3.0);  // thin separators
    fragColor = vec4(vec3(0.5 + 0.5 * v) * gap, 1.0);
}
