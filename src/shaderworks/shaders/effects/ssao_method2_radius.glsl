// description: the radius r_i of the disk (or sphere) that stands for the surface around one
//   SSAO method-2 sample q (lecture slides 55-56: "should the radius of sample disks/spheres
//   depend on the distance d_i?"). Camera space: the viewpoint is the origin.
// use: float ssaoMethod2Radius(vec3 p, vec3 q, vec3 nq, float R, float samples,
//                              float diskRadius, float diskScale)
//   p receiver, q sample, nq the sample's unit normal, R the neighbourhood radius, samples
//   the number of samples N spread over the screen-space disk of R
// options: RADIUS_MODE 0 (default): r_i = diskRadius, the same for every sample;
//   1 "footprint": the disk covers the surface area its share of the screen-space disk sees,
//     r_i = diskScale * R * (d_i / d_p) / sqrt(N * cos(tilt)) with d_i = |q|, d_p = |p| the
//     distances from the viewpoint (a pixel's footprint grows like d_i^2) and tilt the angle
//     between nq and the view ray (cos clamped at 0.2);
//   2 "receiver distance": r_i = diskRadius * 2 |q - p| / R (diskRadius at |q - p| = R/2),
//     so every disk subtends about the same solid angle from p
#ifndef SW_SSAO_METHOD2_RADIUS
#define SW_SSAO_METHOD2_RADIUS
#ifndef RADIUS_MODE
#define RADIUS_MODE 0
#endif
float ssaoMethod2Radius(vec3 p, vec3 q, vec3 nq, float R, float samples, float diskRadius,
                        float diskScale)
{
#if RADIUS_MODE == 1
    float tilt = max(abs(dot(nq, normalize(q))), 0.2);
    return diskScale * R * (length(q) / max(length(p), 1e-6)) / sqrt(samples * tilt);
#elif RADIUS_MODE == 2
    return diskRadius * 2.0 * length(q - p) / R;
#else
    return diskRadius;
#endif
}
#endif
