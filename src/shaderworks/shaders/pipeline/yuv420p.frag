#version 330 core
// description: an 8-bit RGB image as the bytes of one yuv420p frame (what H.264 stores).
// The target holds four bytes per RGBA8 texel, `padded.x / 4` texels wide and
// `padded.y * 3 / 2` rows high, read back in order: first the Y plane (padded.x x
// padded.y), then U and V (half width and height each), two chroma rows to a texel row
// (so padded.x must be a multiple of 8). Compiled twice: with LUMA defined it writes the
// Y rows, without it the chroma rows (each draw limited to its rows by the viewport). Rows are taken from the top of the image (GL's
// row 0 is the bottom), so the frame needs no flip; an odd size is padded by repeating the
// last column or row. BT.601, limited range: what ffmpeg applies to rgb24 input by default.
uniform sampler2D image;  // the rendered colour (8-bit, or float: clamped to [0, 1])
uniform ivec2 size;       // the image's width and height
uniform ivec2 padded;     // both rounded up to even
out vec4 bytes;

vec3 top_down(int x, int y)
{
    ivec2 p = min(ivec2(x, y), size - 1);
    // clamped as an 8-bit read-back is (a project may output a float target)
    return clamp(texelFetch(image, ivec2(p.x, size.y - 1 - p.y), 0).rgb, 0.0, 1.0);
}

float luma(int x, int y)
{
    return (16.0 + 219.0 * dot(top_down(x, y), vec3(0.299, 0.587, 0.114))) / 255.0;
}

float chroma(int cx, int cy, vec3 weights)
{
    int x = 2 * cx;
    int y = 2 * cy;
    vec3 mean = 0.25 * (top_down(x, y) + top_down(x + 1, y) + top_down(x, y + 1)
                        + top_down(x + 1, y + 1));
    return (128.0 + 224.0 * dot(mean, weights)) / 255.0;
}

void main()
{
    // Texel coordinates only, no integer division: llvmpipe splits a vector division
    // into one per lane.
    int x = 4 * int(gl_FragCoord.x);  // the first of the texel's four bytes in its row
    int row = int(gl_FragCoord.y);
    // Two draws, one per region: llvmpipe runs both sides of a branch for every fragment.
#ifdef LUMA
    bytes = vec4(luma(x, row), luma(x + 1, row), luma(x + 2, row), luma(x + 3, row));
#else
    int half_width = padded.x / 2;
    int right = x >= half_width ? 1 : 0;
    int cy = 2 * (row - padded.y) + right;
    int cx = x - right * half_width;
    int plane = cy >= padded.y / 2 ? 1 : 0;  // 0: U (Cb), 1: V (Cr)
    cy -= plane * (padded.y / 2);
    vec3 weights = plane == 0 ? vec3(-0.168736, -0.331264, 0.5)
                              : vec3(0.5, -0.418688, -0.081312);
    bytes = vec4(chroma(cx, cy, weights), chroma(cx + 1, cy, weights),
                 chroma(cx + 2, cy, weights), chroma(cx + 3, cy, weights));
#endif
}
