// description: the occlusion one SSAO method-2 sample casts on a receiver (lecture slide 55):
//   the surface around the sample q is a disk F_i of radius r (or a sphere, slide 56), and
//   what it hides of the receiver's cosine-weighted hemisphere is its projection onto it, in
//   [0, 1] (1 = the whole hemisphere). Samples farther than R from the receiver (or behind
//   it, at distance < 1e-4 R) cast nothing, as rays of the reference stop at R.
// use: float ssaoMethod2Occluder(vec3 p, vec3 n, vec3 q, vec3 nq, float r, float R)
//   p, n the receiver and its unit normal; q, nq the sample and its unit normal; one space
// options: SHAPE 0 (default) disks, 1 spheres of radius r centred at q, 2 spheres of radius
//     r inside the surface, touching it at q (centred at q - r nq: a flat neighbourhood
//     then casts nothing on a receiver in its plane);
//   CAP_AREA 0 (default) the disk's area scaled: pi r^2 cos(beta) / (pi d^2) (at most 1);
//     1 the exact cosine-weighted area of the spherical cap the disk or sphere covers on the
//     hemisphere, cut at the horizon (ssaoMethod2Cap);
//   ORIENT 0 (default) disks face the receiver; 1 disks lie perpendicular to the sample's
//     normal, so a disk seen edge-on from p covers nothing (the area seen is pi r^2 |cos e|,
//     e the angle between nq and the direction to p; for the exact cap, the cap of that
//     area). Spheres look the same from every side: ORIENT does not change them.
#ifndef SW_SSAO_METHOD2_OCCLUDER
#define SW_SSAO_METHOD2_OCCLUDER
#include <shaderworks/effects/ssao_method2_cap.glsl>
#ifndef SHAPE
#define SHAPE 0
#endif
#ifndef CAP_AREA
#define CAP_AREA 0
#endif
#ifndef ORIENT
#define ORIENT 0
#endif
float ssaoMethod2Occluder(vec3 p, vec3 n, vec3 q, vec3 nq, float r, float R)
{
#if SHAPE == 2
    vec3 v = q - r * nq - p;
#else
    vec3 v = q - p;
#endif
    float d = length(v);
    if (d > R || d < 1e-4 * R) {
        return 0.0;
    }
    vec3 w = v / d;
    float cosBeta = dot(n, w);
    float area = r * r;  // the area seen from p, over pi
#if ORIENT == 1 && SHAPE == 0
    area *= abs(dot(nq, w));  // both sides of a surface block a ray
#endif
#if CAP_AREA == 1
#if SHAPE != 0
    float sinAlphaSq = min(area / (d * d), 1.0);  // a sphere's silhouette cone
#else
    float sinAlphaSq = area / (area + d * d);  // a facing disk's cone (of equal area)
#endif
    return ssaoMethod2Cap(cosBeta, sinAlphaSq);
#else
    return min(area * max(cosBeta, 0.0) / (d * d), 1.0);
#endif
}
#endif
