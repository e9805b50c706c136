// description: the exact Fresnel reflectance of a dielectric interface for unpolarised light:
//   the mean of the s- and p-polarised reflectances, (rs^2 + rp^2) / 2, with
//   rs = (n1 cos_i - n2 cos_t) / (n1 cos_i + n2 cos_t), rp = (n2 cos_i - n1 cos_t) /
//   (n2 cos_i + n1 cos_t) and Snell's law for cos_t; 1 beyond the critical angle (total
//   internal reflection). cos_i as for refraction_fresnel_schlick, clamped to [0, 1].
// use: float refraction_fresnel_exact(float cos_i, float n1, float n2)
#ifndef SW_REFRACTION_FRESNEL_EXACT
#define SW_REFRACTION_FRESNEL_EXACT
float refraction_fresnel_exact(float cos_i, float n1, float n2)
{
    float ci = clamp(cos_i, 0.0, 1.0);
    float ratio = n1 / n2;
    float sin2_t = ratio * ratio * (1.0 - ci * ci);
    if (sin2_t >= 1.0) return 1.0;  // total internal reflection
    float ct = sqrt(1.0 - sin2_t);
    float rs = (n1 * ci - n2 * ct) / (n1 * ci + n2 * ct);
    float rp = (n2 * ci - n1 * ct) / (n2 * ci + n1 * ct);
    return 0.5 * (rs * rs + rp * rp);
}
#endif
