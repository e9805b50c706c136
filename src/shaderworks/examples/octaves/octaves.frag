#version 330 core
// Octaves and persistence (lecture slides 19-21): fBm of Perlin noise with 1, 2, 4 and 8
// octaves (top row, persistence 1/2: pink noise) and the same with persistence 1 (bottom
// row: white noise, every octave as strong as the first).
#include <shaderworks/noise/perlin_noise.glsl>
#include <shaderworks/noise/fbm.glsl>

uniform vec2 Resolution;
uniform float Frequency;        // @ui min=1 max=16 step=0.5 default=3
uniform float Lacunarity;       // @ui min=1.5 max=3 step=0.05 default=2

in vec2 uv;
out vec4 fragColor;

void main()
{
    vec2 cell = floor(uv * vec2(4.0, 2.0));
    vec2 local = fract(uv * vec2(4.0, 2.0));
    int octaves = 1 << int(cell.x);                    // 1, 2, 4, 8
    float persistence = cell.y > 0.5 ? 0.5 : 1.0;      // top row (y up) pink, bottom white
    vec2 p = local * vec2(Resolution.x / 4.0, Resolution.y / 2.0) / (Resolution.y / 2.0) * Frequency;
    float v = fbm(p, octaves, Lacunarity, persistence, 2u);
    vec2 edge = min(local, 1.0 - local) * vec2(Resolution.x / 4.0, Resolution.y / 2.0);
    float gap = step(1.5, min(edge.x, edge.y));
    fragColor = vec4(vec3(0.5 + 0.5 * v) * gap, 1.0);
}
