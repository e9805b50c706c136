#version 330 core
// Domain-warped noise (the idea of lecture slide 45: different frequencies in different
// parts of the image): perlin(p + amount * g(p)) with a noise g, for amounts 0, 0.6 and 2
// from left to right.
#include <shaderworks/noise/warped_noise.glsl>

uniform vec2 Resolution;
uniform float Frequency;        // @ui min=1 max=16 step=0.5 default=3
uniform float MaxAmount;        // @ui min=0 max=4 step=0.1 default=2

in vec2 uv;
out vec4 fragColor;

void main()
{
    float panel = floor(uv.x * 3.0);
    float amount = panel < 0.5 ? 0.0 : (panel < 1.5 ? 0.3 * MaxAmount : MaxAmount);
    vec2 p = vec2(fract(uv.x * 3.0) * Resolution.x / 3.0, uv.y * Resolution.y)
           / Resolution.y * Frequency;
    float v = warped_noise(p, amount, 21u);
    vec3 color = mix(vec3(0.08, 0.16, 0.3), vec3(0.95, 0.85, 0.6), 0.5 + 0.5 * v);
    float gap = step(0.004, abs(fract(uv.x * 3.0 + 0.5) - 0.5) / 3.0);
    fragColor = vec4(color * gap, 1.0);
}
