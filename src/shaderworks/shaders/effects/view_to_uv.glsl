// description: where a camera-space point lands on the screen: its uv (0..1 over the
//   target) through the projection matrix, and its window depth in z (issue 12, SSAO).
// use: vec3 view_to_uv(vec3 viewPosition, mat4 projection)
#ifndef SW_VIEW_TO_UV
#define SW_VIEW_TO_UV
vec3 view_to_uv(vec3 viewPosition, mat4 projection)
{
    vec4 clip = projection * vec4(viewPosition, 1.0);
    return clip.xyz / clip.w * 0.5 + 0.5;
}
#endif
