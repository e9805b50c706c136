// description: the camera-space position of a pixel reconstructed from its window depth
//   (what a depth texture holds, in [0, 1]) and its uv (0..1 over the target), through the
//   inverse of the projection matrix the G-buffer pass used (issue 12, SSAO).
// use: vec3 view_position_from_depth(vec2 uv, float depth, mat4 inverseProjection)
#ifndef SW_VIEW_POSITION_FROM_DEPTH
#define SW_VIEW_POSITION_FROM_DEPTH
vec3 view_position_from_depth(vec2 uv, float depth, mat4 inverseProjection)
{
    vec4 ndc = vec4(vec3(uv, depth) * 2.0 - 1.0, 1.0);
    vec4 view = inverseProjection * ndc;
    return view.xyz / view.w;
}
#endif
