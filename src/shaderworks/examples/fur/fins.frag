#version 330 core
// Fins: the strands seen from the side (shaderworks/fur/fur_fin_strand.glsl), shaded like
// the shells, faded where the fin turns edge-on to the eye.
#include <shaderworks/fur/fur_fin_strand.glsl>
#include <shaderworks/fur/fur_color.glsl>
#include <shaderworks/fur/fur_shade.glsl>

uniform vec3 CameraPosition;
uniform vec3 LightPos;

uniform float FinRadius;        // @ui min=0.05 max=0.5 step=0.01 default=0.3
uniform float FinOpacity;       // @ui min=0 max=1 step=0.01 default=0.85
uniform float MinLength;        // @ui min=0 max=1 step=0.01 default=0.35
uniform vec3 FurColor;          // @ui color default=#a8683a
uniform vec3 SpotColor;         // @ui color default=#3b2417
uniform float SpotFrequency;    // @ui min=0.5 max=16 step=0.1 default=3.0
uniform float TipTint;          // @ui min=0 max=1 step=0.01 default=0.35
uniform float RootShade;        // @ui min=0 max=1 step=0.01 default=0.5
uniform float Shininess;        // @ui min=1 max=200 step=1 default=48

in vec2 FinCoord;
in vec3 FinWorld;
in vec3 FinNormal;
in vec3 FinTangent;
in vec3 FinModel;

out vec4 FragColor;

void main()
{
    float h = FinCoord.y;
    float coverage = fur_fin_strand(FinCoord.x, h, FinRadius, MinLength, 5u);
    vec3 n = normalize(FinNormal);
    vec3 v = normalize(CameraPosition - FinWorld);
    // a fin stands along the normal: it is seen face-on where the skin is seen edge-on
    float facing = 1.0 - abs(dot(n, v));
    float alpha = coverage * FinOpacity * smoothstep(0.4, 0.9, facing);
    if (alpha <= 0.0) {
        discard;
    }
    vec3 t = normalize(FinTangent);
    vec3 colour = fur_color(FinModel, h, FurColor, SpotColor, TipTint, SpotFrequency, 4u);
    vec3 l = normalize(LightPos - FinWorld);
    FragColor = vec4(fur_shade(colour, t, n, l, v, h, RootShade, Shininess), alpha);
}
