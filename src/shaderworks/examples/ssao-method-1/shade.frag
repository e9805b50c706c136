#version 330 core
// The SSAO examples' final pass: a white clay material lit by a sky-like ambient term
// scaled by the blurred AO (the factor in the lighting model, slide 54) plus a little
// diffuse light, so the occlusion is what shapes the picture.
in vec2 uv;

uniform sampler2D gPosition;
uniform sampler2D gNormal;
uniform sampler2D aoTex;
uniform vec3 LightPos;      // world space
uniform mat4 CameraMatrix;  // world to view

out vec4 fragColor;

void main() {
    ivec2 pixel = ivec2(gl_FragCoord.xy);
    vec4 p = texelFetch(gPosition, pixel, 0);
    if (p.w == 0.0) {
        fragColor = vec4(0.18, 0.2, 0.24, 1.0);
        return;
    }
    vec3 n = normalize(texelFetch(gNormal, pixel, 0).xyz);
    vec3 l = normalize((CameraMatrix * vec4(LightPos, 1.0)).xyz - p.xyz);
    float ao = texelFetch(aoTex, pixel, 0).r;
    vec3 albedo = vec3(0.9, 0.88, 0.84);
    vec3 color = albedo * (0.8 * ao + 0.25 * max(dot(n, l), 0.0));
    fragColor = vec4(color, 1.0);
}
