#version 330 core
// Lit scene objects; the room's walls get a checkerboard (Checker > 0) so reflections
// show where they come from.
#include <shaderworks/lighting/lighting_model.glsl>

uniform vec3 CameraPosition;
uniform vec3 LightPos;
uniform float Checker;          // @ui min=0 max=16 step=1 default=0 label="Checker squares per unit uv (0: off)"

in CubeVertex {
    vec3 world;
    vec3 normal;
    vec2 uv;
    vec4 color;
} fin;

out vec4 FragColor;

void main()
{
    vec3 n = normalize(fin.normal);
    vec3 v = normalize(CameraPosition - fin.world);
    if (dot(n, v) < 0.0) {
        n = -n;  // the room is seen from inside
    }
    vec3 l = normalize(LightPos - fin.world);
    vec3 colour = fin.color.rgb;
    if (Checker > 0.0) {
        vec2 square = floor(fin.uv * Checker);
        colour *= mod(square.x + square.y, 2.0) < 1.0 ? 1.0 : 0.55;
    }
    FragColor = vec4(colour * lightingModel(n, l, v, 24.0).rgb, 1.0);
}
