// description: the main() shaderworks appends to a Shadertoy image shader (which defines
// mainImage and no main): one call per pixel with the pixel's centre, the colour written
// as mainImage left it, alpha included.
out vec4 sw_ShadertoyColor;
void main()
{
    vec4 color = vec4(0.0);
    mainImage(color, gl_FragCoord.xy);
    sw_ShadertoyColor = color;
}
