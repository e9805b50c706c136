#version 330 core
// Ambient light weighted by the SSAO accessibility ("as a factor in the lighting model",
// slide 54), plus a little diffuse light so the shapes read.
in vec2 uv;

uniform sampler2D gPosition;
uniform sampler2D gNormal;
uniform sampler2D aoTex;
uniform mat4 CameraMatrix;
uniform vec3 LightPos;
uniform vec3 Albedo;   // @ui color default=0.85,0.82,0.76
uniform float Ambient;  // @ui min=0 max=1 step=0.01 default=0.8

out vec4 fragColor;

void main()
{
    ivec2 pixel = ivec2(gl_FragCoord.xy);
    vec4 p = texelFetch(gPosition, pixel, 0);
    if (p.w == 0.0) {
        fragColor = vec4(0.16, 0.18, 0.22, 1.0);
        return;
    }
    vec3 n = normalize(texelFetch(gNormal, pixel, 0).xyz);
    vec3 l = normalize((CameraMatrix * vec4(LightPos, 1.0)).xyz - p.xyz);
    float accessibility = texelFetch(aoTex, pixel, 0).r;
    vec3 color = Albedo * (Ambient * accessibility + 0.3 * max(dot(n, l), 0.0));
    fragColor = vec4(color, 1.0);
}
