// Image: what is shown. iChannel0..3 are Buffers A..D, drawn earlier this frame.
void mainImage(out vec4 fragColor, in vec2 fragCoord)
{
    vec2 uv = fragCoord / iResolution.xy;
    vec3 trail = texture(iChannel1, uv).rgb;      // Buffer B: A blurred
    vec3 glow = texture(iChannel2, uv).rgb;       // Buffer C: B averaged
    float ripple = texture(iChannel3, uv).r;      // Buffer D: the waves' height
    vec3 colour = trail + 0.5 * glow + ripple * vec3(0.2, 0.4, 0.6);
    fragColor = vec4(colour, 1.0);
}
