// description: the 4x4 blur after an SSAO pass that covers one 4x4 noise tile exactly,
//   averaging only covered G-buffer texels (position.w = 1) so the background's 1.0 does
//   not bleed into the edges of objects. The background stays 1.
// use: a fullscreen pass with inputs aoTex (the raw AO) and gPosition
#version 330 core
in vec2 uv;

uniform sampler2D aoTex;
uniform sampler2D gPosition;

out vec4 ao;

void main() {
    ivec2 pixel = ivec2(gl_FragCoord.xy);
    ivec2 size = textureSize(aoTex, 0);
    if (texelFetch(gPosition, pixel, 0).w == 0.0) {
        ao = vec4(1.0);
        return;
    }
    float sum = 0.0;
    float weight = 0.0;
    for (int y = -2; y < 2; ++y) {
        for (int x = -2; x < 2; ++x) {
            ivec2 q = clamp(pixel + ivec2(x, y), ivec2(0), size - 1);
            float w = texelFetch(gPosition, q, 0).w;
            sum += w * texelFetch(aoTex, q, 0).r;
            weight += w;
        }
    }
    ao = vec4(sum / weight);  // weight >= 1: the centre texel is covered
}
