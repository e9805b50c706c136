// description: Jimenez's interleaved gradient noise: a number in [0, 1) per pixel that
//   varies fast between neighbours, for per-pixel rotations/offsets a small blur removes
//   (issue 12, the horizon-based SSAO).
// use: float interleaved_noise(vec2 fragCoord)
#ifndef SW_INTERLEAVED_NOISE
#define SW_INTERLEAVED_NOISE
float interleaved_noise(vec2 fragCoord)
{
    return fract(52.9829189 * fract(dot(floor(fragCoord), vec2(0.06711056, 0.00583715))));
}
#endif
