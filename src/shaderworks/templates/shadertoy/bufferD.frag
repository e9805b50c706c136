// Buffer D: ripples. Red holds the height, green last frame's height (iChannel0 is this
// buffer's previous frame); a drop falls every 45 frames.
void mainImage(out vec4 fragColor, in vec2 fragCoord)
{
    vec2 texel = 1.0 / iResolution.xy;
    vec2 uv = fragCoord * texel;
    vec2 now = texture(iChannel0, uv).rg;
    float around = texture(iChannel0, uv + vec2(texel.x, 0.0)).r
                 + texture(iChannel0, uv - vec2(texel.x, 0.0)).r
                 + texture(iChannel0, uv + vec2(0.0, texel.y)).r
                 + texture(iChannel0, uv - vec2(0.0, texel.y)).r;
    float height = (2.0 * now.r - now.g + 0.2 * (around - 4.0 * now.r)) * 0.985;
    float drop = float(iFrame / 45);
    vec2 at = iResolution.xy * (0.5 + 0.3 * vec2(cos(drop * 2.4), sin(drop * 1.7)));
    if (iFrame % 45 == 0 && length(fragCoord - at) < 4.0)
        now.r = height = 1.0;  // at rest: last frame's height the same
    fragColor = vec4(height, now.r, 0.0, 1.0);
}
