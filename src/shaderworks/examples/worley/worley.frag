#version 330 core
// Worley (cellular) noise (lecture slides 35-40): F1, F2, F2 - F1 and octaves of F1 with
// increasing point density (slide 37), from left to right.
#include <shaderworks/noise/worley_noise.glsl>
#include <shaderworks/noise/worley_octaves.glsl>

uniform vec2 Resolution;
uniform float Frequency;        // @ui min=1 max=20 step=0.5 default=5
uniform float Jitter;           // @ui min=0 max=1 step=0.01 default=1

in vec2 uv;
out vec4 fragColor;

void main()
{
    float panel = floor(uv.x * 4.0);
    vec2 p = vec2(fract(uv.x * 4.0) * Resolution.x / 4.0, uv.y * Resolution.y)
           / Resolution.y * Frequency;
    vec4 F = worley_noise(p, Jitter, 4u);
    float v = panel < 0.5 ? F.x
            : panel < 1.5 ? F.y - 0.3
            : panel < 2.5 ? 2.0 * (F.y - F.x)
                          : worley_octaves(p, 4, 2.0, 0.5, Jitter, 4u) / 1.875;  // / sum of gains
    float gap = step(0.003, abs(fract(uv.x * 4.0 + 0.5) - 0.5) / 4.0);
    fragColor = vec4(vec3(clamp(v, 0.0, 1.0)) * gap, 1.0);
}
