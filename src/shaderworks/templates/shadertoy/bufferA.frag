// Buffer A: a dot on a Lissajous path; iChannel0 is this buffer's previous frame, so
// what was drawn fades a little each frame and leaves a trail.
void mainImage(out vec4 fragColor, in vec2 fragCoord)
{
    vec2 uv = fragCoord / iResolution.xy;
    vec3 last = texture(iChannel0, uv).rgb;
    vec2 p = (fragCoord - 0.5 * iResolution.xy) / iResolution.y;
    vec2 centre = 0.35 * vec2(cos(2.0 * iTime), sin(3.0 * iTime));
    float spot = smoothstep(0.035, 0.025, length(p - centre));
    fragColor = vec4(max(last * 0.97, spot * vec3(1.0, 0.55, 0.2)), 1.0);
}
