// description: the cosine-weighted solid angle of a spherical cap seen from a receiver, over
//   pi: (1/pi) * integral over the cap's directions w of max(n.w, 0) dw, exact, with the part
//   of the cap below the receiver's horizon cut off (SSAO method 2, lecture slide 56: "compute
//   the area of the spherical cap on the hemisphere covered by the sample disks"). A cap of
//   half-angle alpha whose axis makes the angle beta with the normal n gives
//   sin^2(alpha) cos(beta) while it lies wholly above the horizon, 0 wholly below, and the
//   closed form of the clipped cap in between. 1 = the whole hemisphere.
// use: float ssaoMethod2Cap(float cosBeta, float sinAlphaSq)
//   cosBeta = dot(n, axis) in [-1, 1]; sinAlphaSq = sin^2 of the half-angle in [0, 1]
//   (a disk of radius r facing the receiver at distance d: r^2 / (r^2 + d^2); a sphere of
//   radius r at centre distance d: r^2 / d^2)
#ifndef SW_SSAO_METHOD2_CAP
#define SW_SSAO_METHOD2_CAP
float ssaoMethod2Cap(float cosBeta, float sinAlphaSq)
{
    const float PI = 3.14159265358979;
    float s2 = clamp(sinAlphaSq, 0.0, 1.0);
    float c = clamp(cosBeta, -1.0, 1.0);
    float sinAlpha = sqrt(s2);
    if (c >= sinAlpha) {
        return s2 * c;  // the whole cap above the horizon
    }
    if (c <= -sinAlpha) {
        return 0.0;  // the whole cap below it
    }
    // The horizon cuts the cap: integrate the part above it in closed form.
    float sinBeta = sqrt(max(1.0 - c * c, 1e-12));
    float cotAlpha = sqrt(max(1.0 - s2, 0.0)) / max(sinAlpha, 1e-12);
    float y = clamp(-cotAlpha * c / sinBeta, -1.0, 1.0);
    float z = sinBeta * sqrt(max(1.0 - y * y, 0.0));
    float f = (c * acos(y) - cotAlpha * z) * s2 + atan(z, cotAlpha);
    return clamp(f / PI, 0.0, 1.0);
}
#endif
