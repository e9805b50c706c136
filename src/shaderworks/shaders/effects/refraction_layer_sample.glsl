// description: read a surface layer (refraction_surface.frag's map: camera-space normal in
//   xyz, view depth -z in w, all 0 where nothing was drawn) at texture coordinates uv:
//   bilinear over the four nearest texels, weighted over the covered ones only, so that a
//   silhouette does not blend depths with the empty background. Returns vec4(0) where none
//   of the four is covered; the normal comes back unnormalised.
// use: vec4 refraction_layer_sample(sampler2D layer, vec2 uv)
#ifndef SW_REFRACTION_LAYER_SAMPLE
#define SW_REFRACTION_LAYER_SAMPLE
vec4 refraction_layer_sample(sampler2D layer, vec2 uv)
{
    ivec2 size = textureSize(layer, 0);
    vec2 texel = uv * vec2(size) - 0.5;
    ivec2 base = ivec2(floor(texel));
    vec2 f = texel - vec2(base);
    vec4 sum = vec4(0.0);
    float weight = 0.0;
    for (int j = 0; j < 2; ++j) {
        for (int i = 0; i < 2; ++i) {
            ivec2 at = clamp(base + ivec2(i, j), ivec2(0), size - 1);
            vec4 value = texelFetch(layer, at, 0);
            float w = (i == 0 ? 1.0 - f.x : f.x) * (j == 0 ? 1.0 - f.y : f.y);
            if (value.w > 0.0) {
                sum += w * value;
                weight += w;
            }
        }
    }
    return weight > 0.0 ? sum / weight : vec4(0.0);
}
#endif
