#version 120
// Slide 5's fragment shader side: the same varyings; gl_FragColor is predefined.
uniform vec3 LightPos;
uniform mat4 CameraMatrix;

varying vec4 position_camSpace;
varying vec3 normal_camSpace;
varying vec4 color;

void main()
{
    vec3 light_camSpace = (CameraMatrix * vec4(LightPos, 1.0)).xyz;
    vec3 toLight = normalize(light_camSpace - position_camSpace.xyz);
    float diffuse = max(dot(normalize(normal_camSpace), toLight), 0.0);
    gl_FragColor = vec4(color.rgb * (0.2 + 0.8 * diffuse), 1.0);
}
