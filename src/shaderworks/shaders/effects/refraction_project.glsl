// description: where the camera-space point p lands in a map rendered from the viewpoint
//   (slide 62: "use the projection of M to index the depth map"): texture coordinates in
//   [0, 1]^2 (outside for points off screen; meaningless for p.z >= 0, behind the eye).
// use: vec2 refraction_project(mat4 projection, vec3 p)
#ifndef SW_REFRACTION_PROJECT
#define SW_REFRACTION_PROJECT
vec2 refraction_project(mat4 projection, vec3 p)
{
    vec4 clip = projection * vec4(p, 1.0);
    return clip.xy / clip.w * 0.5 + 0.5;
}
#endif
