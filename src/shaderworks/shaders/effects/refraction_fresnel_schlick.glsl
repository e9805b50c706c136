// description: Schlick's approximation of the Fresnel reflectance of a dielectric interface
//   (slide 66, "combination of reflected and refracted rays with Fresnel terms"):
//   R0 + (1 - R0) (1 - cos_i)^5 with R0 = ((n1 - n2) / (n1 + n2))^2. cos_i is the cosine
//   between the incoming ray (reversed) and the normal on the incoming side, clamped to
//   [0, 1]. Seen from the denser side (n1 > n2) it is exact only far from the critical angle
//   (it knows no total internal reflection).
// use: float refraction_fresnel_schlick(float cos_i, float n1, float n2)
#ifndef SW_REFRACTION_FRESNEL_SCHLICK
#define SW_REFRACTION_FRESNEL_SCHLICK
float refraction_fresnel_schlick(float cos_i, float n1, float n2)
{
    float r0 = (n1 - n2) / (n1 + n2);
    r0 *= r0;
    float m = 1.0 - clamp(cos_i, 0.0, 1.0);
    float m2 = m * m;
    return r0 + (1.0 - r0) * m2 * m2 * m;
}
#endif
