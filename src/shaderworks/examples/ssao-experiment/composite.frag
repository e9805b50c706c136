#version 330 core
// The nine method-2 variants in a 3x3 grid (variant 1 top left, row by row): each tile is
// its variant's accessibility, blurred 4x4 (the block its per-pixel rotation repeats over,
// leaving out the background and other depths), as ambient light plus a little diffuse.
in vec2 uv;

uniform sampler2D gPosition;
uniform sampler2D gNormal;
uniform sampler2D ao1;
uniform sampler2D ao2;
uniform sampler2D ao3;
uniform sampler2D ao4;
uniform sampler2D ao5;
uniform sampler2D ao6;
uniform sampler2D ao7;
uniform sampler2D ao8;
uniform sampler2D ao9;
uniform mat4 CameraMatrix;
uniform vec2 Resolution;  // the output size
uniform vec3 LightPos;
uniform float blurDepth;  // @ui min=0.001 max=10 step=0.01 default=0.25

out vec4 fragColor;

float blurred(sampler2D aoTex, ivec2 pixel, float z)
{
    ivec2 size = textureSize(aoTex, 0);
    float sum = 0.0;
    float count = 0.0;
    for (int x = -2; x < 2; ++x) {
        for (int y = -2; y < 2; ++y) {
            ivec2 at = clamp(pixel + ivec2(x, y), ivec2(0), size - 1);
            vec4 other = texelFetch(gPosition, at, 0);
            if (other.w != 0.0 && abs(other.z - z) <= blurDepth) {
                sum += texelFetch(aoTex, at, 0).r;
                count += 1.0;
            }
        }
    }
    return count > 0.0 ? sum / count : 1.0;
}

void main()
{
    vec2 tileSize = vec2(textureSize(gPosition, 0));
    vec2 cell = Resolution / 3.0;  // a tile's size on screen
    ivec2 tile = clamp(ivec2(floor(gl_FragCoord.xy / cell)), ivec2(0), ivec2(2));
    vec2 local = gl_FragCoord.xy - vec2(tile) * cell;
    ivec2 pixel = clamp(ivec2(local * tileSize / cell), ivec2(0), ivec2(tileSize) - 1);
    // a thin frame between the tiles
    if (any(lessThan(local, vec2(1.0)))) {
        fragColor = vec4(0.05, 0.05, 0.07, 1.0);
        return;
    }
    vec4 p = texelFetch(gPosition, pixel, 0);
    if (p.w == 0.0) {
        fragColor = vec4(0.16, 0.18, 0.22, 1.0);
        return;
    }
    int index = (2 - tile.y) * 3 + tile.x;  // row 0 at the top
    float a;
    if (index == 0) a = blurred(ao1, pixel, p.z);
    else if (index == 1) a = blurred(ao2, pixel, p.z);
    else if (index == 2) a = blurred(ao3, pixel, p.z);
    else if (index == 3) a = blurred(ao4, pixel, p.z);
    else if (index == 4) a = blurred(ao5, pixel, p.z);
    else if (index == 5) a = blurred(ao6, pixel, p.z);
    else if (index == 6) a = blurred(ao7, pixel, p.z);
    else if (index == 7) a = blurred(ao8, pixel, p.z);
    else a = blurred(ao9, pixel, p.z);
    vec3 n = normalize(texelFetch(gNormal, pixel, 0).xyz);
    vec3 l = normalize((CameraMatrix * vec4(LightPos, 1.0)).xyz - p.xyz);
    vec3 albedo = vec3(0.85, 0.82, 0.76);
    fragColor = vec4(albedo * (0.8 * a + 0.3 * max(dot(n, l), 0.0)), 1.0);
}
