// description: baked ambient occlusion as a factor in the lighting model (lecture slide
//   52): the ambient term times the accessibility A (1 open, 0 occluded), the direct term
//   times mix(1, A, directShare) (0: AO touches only the ambient light, as in the
//   rendering-equation derivation of slide 51; 1: it darkens all light, a common cheat).
// use: float aoLightingFactor(float ambient, float direct, float accessibility,
//   float directShare) -> the intensity to multiply a base colour with
#ifndef SW_AMBIENT_OCCLUSION_FACTOR
#define SW_AMBIENT_OCCLUSION_FACTOR
float aoLightingFactor(float ambient, float direct, float accessibility, float directShare)
{
    return ambient * accessibility + direct * mix(1.0, accessibility, directShare);
}
#endif
