#version 330 core
// Two-sided Phong: through the gaps the inside of the surface shows, in a darker tone.
#include <shaderworks/lighting/lighting_model.glsl>

uniform vec3 LightPos;
uniform vec3 CameraPosition;
uniform vec4 FrontColor;   // @ui color default=#4f8fd6ff
uniform vec4 BackColor;    // @ui color default=#7a4a2aff
uniform float Shininess;   // @ui min=1 max=128 step=1 default=32

in vec3 gWorld;
in vec3 gNormal;

out vec4 fragColor;

void main()
{
    vec3 normal = normalize(gl_FrontFacing ? gNormal : -gNormal);
    vec3 lightVector = normalize(LightPos - gWorld);
    vec3 viewVector = normalize(CameraPosition - gWorld);
    vec4 base = gl_FrontFacing ? FrontColor : BackColor;
    fragColor = vec4((base * lightingModel(normal, lightVector, viewVector, Shininess)).rgb, 1.0);
}
