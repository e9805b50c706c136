#version 330 core
// The fragment side of slide 3: the rasterizer interpolated every member of the block.
uniform vec3 LightPos;          // world space
uniform mat4 CameraMatrix;      // world to camera

in VertexAttributes
{
    vec4 position_camSpace;
    vec3 normal_camSpace;
    vec4 color;
} frag;

out vec4 fragColor;

void main()
{
    vec3 light_camSpace = (CameraMatrix * vec4(LightPos, 1.0)).xyz;
    vec3 toLight = normalize(light_camSpace - frag.position_camSpace.xyz);
    float diffuse = max(dot(normalize(frag.normal_camSpace), toLight), 0.0);
    fragColor = vec4(frag.color.rgb * (0.2 + 0.8 * diffuse), 1.0);
}
