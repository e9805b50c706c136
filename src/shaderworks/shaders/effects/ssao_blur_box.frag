// description: the tutorial SSAO's blur: a plain 4x4 box filter over the AO texture
//   (offsets -2..1, the tile of the 4x4 noise), background texels included.
// use: a fullscreen pass with input aoTex
#version 330 core
in vec2 uv;

uniform sampler2D aoTex;

out vec4 ao;

void main() {
    vec2 texel = 1.0 / vec2(textureSize(aoTex, 0));
    float sum = 0.0;
    for (int x = -2; x < 2; ++x) {
        for (int y = -2; y < 2; ++y) {
            sum += texture(aoTex, uv + vec2(float(x), float(y)) * texel).r;
        }
    }
    ao = vec4(sum / 16.0);
}
