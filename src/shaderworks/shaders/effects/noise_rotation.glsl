// description: the tangent frame of a receiver turned about its normal by a per-pixel
//   rotation from a tiled noise texture (issue 12, SSAO's 4x4 noise): the noise texel
//   under pixel `fragCoord` gives a vector, Gram-Schmidt against n makes the tangent.
//   The returned matrix takes kernel points (+z = normal) to the normal's space.
// use: mat3 noise_rotation(sampler2D noiseTex, vec2 fragCoord, vec3 n)
#ifndef SW_NOISE_ROTATION
#define SW_NOISE_ROTATION
mat3 noise_rotation(sampler2D noiseTex, vec2 fragCoord, vec3 n)
{
    ivec2 size = textureSize(noiseTex, 0);
    vec3 r = texelFetch(noiseTex, ivec2(fragCoord) % size, 0).xyz * 2.0 - 1.0;
    r.z = 0.0;
    // a direction nearly along n cannot make a tangent: fall back to any perpendicular
    vec3 t = r - n * dot(r, n);
    if (dot(t, t) < 1e-6) {
        t = abs(n.x) < 0.9 ? cross(n, vec3(1.0, 0.0, 0.0)) : cross(n, vec3(0.0, 1.0, 0.0));
    }
    t = normalize(t);
    return mat3(t, cross(n, t), n);
}
#endif
