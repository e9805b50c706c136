// description: shadertoy_main.glsl for a Shadertoy shader that declares #version 100 or a
// desktop version below 130 (no out variables there): the colour goes to gl_FragColor.
void main()
{
    vec4 color = vec4(0.0);
    mainImage(color, gl_FragCoord.xy);
    gl_FragColor = color;
}
