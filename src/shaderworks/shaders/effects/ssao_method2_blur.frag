// description: the 4x4 blur after SSAO method 2: averages the 4x4 block of AO values the
//   per-pixel sample rotation repeats over, leaving out background pixels and pixels whose
//   camera-space depth differs from the centre's by more than `blurDepth` (so AO does not
//   bleed across silhouettes). Writes the blurred accessibility to r.
// use: fragment = "<shaderworks/effects/ssao_method2_blur.frag>",
//   inputs = { aoTex = "ao.ao", gPosition = "gbuffer.position" }
#version 330 core
in vec2 uv;

uniform sampler2D aoTex;
uniform sampler2D gPosition;
uniform float blurDepth;  // @ui min=0.001 max=10 step=0.01 default=0.25 label="blur depth range"

out vec4 ao;

void main()
{
    ivec2 size = textureSize(aoTex, 0);
    ivec2 pixel = ivec2(gl_FragCoord.xy);
    vec4 centre = texelFetch(gPosition, pixel, 0);
    if (centre.w == 0.0) {
        ao = vec4(1.0);
        return;
    }
    float sum = 0.0;
    float count = 0.0;
    for (int x = -2; x < 2; ++x) {
        for (int y = -2; y < 2; ++y) {
            ivec2 at = clamp(pixel + ivec2(x, y), ivec2(0), size - 1);
            vec4 other = texelFetch(gPosition, at, 0);
            if (other.w != 0.0 && abs(other.z - centre.z) <= blurDepth) {
                sum += texelFetch(aoTex, at, 0).r;
                count += 1.0;
            }
        }
    }
    ao = vec4(count > 0.0 ? sum / count : texelFetch(aoTex, pixel, 0).r);
}
