// description: whether the camera-space point p lies inside the transparent object as the
//   depth maps see it (slide 62's test of the midpoint M): in front of the back-face layer
//   (its depth -p.z below the stored back depth at p's projection). Off screen, behind the
//   eye or where the layer is empty counts as outside.
// use: bool refraction_inside(vec3 p, mat4 projection, sampler2D back_layer)
// options: #define REFRACTION_FRONT_LAYER name (off): a sampler2D holding the front faces'
//   layer; then p must also lie behind the front faces (for rays reflected inside, which
//   may head back towards the eye).
#ifndef SW_REFRACTION_INSIDE
#define SW_REFRACTION_INSIDE
#include <shaderworks/effects/view_to_uv.glsl>
#include <shaderworks/effects/refraction_layer_sample.glsl>
bool refraction_inside(vec3 p, mat4 projection, sampler2D back_layer)
{
    if (p.z >= 0.0) return false;
    vec2 uv = view_to_uv(p, projection).xy;
    if (any(lessThan(uv, vec2(0.0))) || any(greaterThan(uv, vec2(1.0)))) return false;
    float depth = -p.z;
    float back = refraction_layer_sample(back_layer, uv).w;
    if (back <= 0.0 || depth > back) return false;
#ifdef REFRACTION_FRONT_LAYER
    float front = refraction_layer_sample(REFRACTION_FRONT_LAYER, uv).w;
    if (front <= 0.0 || depth < front) return false;
#endif
    return true;
}
#endif
