// description: the unit camera-space direction of the view ray through the point uv in
//   [0, 1]^2 of the image (a fullscreen pass's uv), from the inverse projection matrix.
// use: vec3 refraction_camera_ray(mat4 inverse_projection, vec2 uv)
#ifndef SW_REFRACTION_CAMERA_RAY
#define SW_REFRACTION_CAMERA_RAY
vec3 refraction_camera_ray(mat4 inverse_projection, vec2 uv)
{
    vec4 far = inverse_projection * vec4(2.0 * uv - 1.0, 1.0, 1.0);
    return normalize(far.xyz / far.w);
}
#endif
