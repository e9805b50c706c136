// Buffer C: a running average of Buffer B; iChannel0 is this buffer's previous frame.
void mainImage(out vec4 fragColor, in vec2 fragCoord)
{
    vec2 uv = fragCoord / iResolution.xy;
    vec3 last = texture(iChannel0, uv).rgb;
    vec3 now = texture(iChannel1, uv).rgb;
    fragColor = vec4(mix(last, now, 0.05), 1.0);
}
