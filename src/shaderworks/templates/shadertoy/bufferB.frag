// Buffer B: Buffer A (drawn earlier this frame) blurred with a 3x3 box.
void mainImage(out vec4 fragColor, in vec2 fragCoord)
{
    vec3 sum = vec3(0.0);
    for (int y = -1; y <= 1; y++)
        for (int x = -1; x <= 1; x++)
            sum += texture(iChannel0, (fragCoord + vec2(x, y)) / iResolution.xy).rgb;
    fragColor = vec4(sum / 9.0, 1.0);
}
