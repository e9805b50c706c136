// description: a point in the unit hemisphere about +z from two numbers in [0, 1) and a
//   radial fraction: a cosine-weighted direction (u.x picks cos^2 theta, u.y the azimuth)
//   scaled to length `radial` (issue 12, SSAO kernels: radial = (i + 1) / n spreads
//   the points through the volume).
// use: vec3 hemisphere_point(vec2 u, float radial)
#ifndef SW_HEMISPHERE_POINT
#define SW_HEMISPHERE_POINT
vec3 hemisphere_point(vec2 u, float radial)
{
    float sinTheta = sqrt(u.x);
    float cosTheta = sqrt(1.0 - u.x);
    float phi = 6.283185307179586 * u.y;
    return vec3(cos(phi) * sinTheta, sin(phi) * sinTheta, cosTheta) * radial;
}
#endif
