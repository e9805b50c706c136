// description: point i of the n-point Hammersley set in [0, 1)^2: ((i + 0.5) / n, the
//   base-2 radical inverse of i), a low-discrepancy sequence for sample kernels.
// use: vec2 hammersley(uint i, uint n)
#ifndef SW_HAMMERSLEY
#define SW_HAMMERSLEY
vec2 hammersley(uint i, uint n)
{
    uint bits = i;
    bits = (bits << 16u) | (bits >> 16u);
    bits = ((bits & 0x55555555u) << 1u) | ((bits & 0xAAAAAAAAu) >> 1u);
    bits = ((bits & 0x33333333u) << 2u) | ((bits & 0xCCCCCCCCu) >> 2u);
    bits = ((bits & 0x0F0F0F0Fu) << 4u) | ((bits & 0xF0F0F0F0u) >> 4u);
    bits = ((bits & 0x00FF00FFu) << 8u) | ((bits & 0xFF00FF00u) >> 8u);
    return vec2((float(i) + 0.5) / float(n), float(bits) * 2.3283064365386963e-10);
}
#endif
