#version 330 core
// Skin and shells: each shell shows the cross-sections of the strands at its height
// (a procedural hair texture: one random strand per cell of uv * Density, see
// shaderworks/fur/fur_strand.glsl), alpha-blended from the innermost shell outwards.
#include <shaderworks/fur/fur_strand.glsl>
#include <shaderworks/fur/fur_color.glsl>
#include <shaderworks/fur/fur_shade.glsl>

uniform vec3 CameraPosition;
uniform vec3 LightPos;

uniform vec2 Density;           // @ui min=8 max=512 step=1 default=300,104 label="Strands per uv"
uniform float StrandRadius;     // @ui min=0.05 max=0.5 step=0.01 default=0.42
uniform float MinLength;        // @ui min=0 max=1 step=0.01 default=0.35
uniform vec3 FurColor;          // @ui color default=#a8683a
uniform vec3 SpotColor;         // @ui color default=#3b2417
uniform float SpotFrequency;    // @ui min=0.5 max=16 step=0.1 default=3.0
uniform float TipTint;          // @ui min=0 max=1 step=0.01 default=0.35
uniform float RootShade;        // @ui min=0 max=1 step=0.01 default=0.5
uniform float Shininess;        // @ui min=1 max=200 step=1 default=48

in vec3 fWorld;
in vec3 fNormal;
in vec3 fTangent;
in vec3 fModel;
in vec2 fUV;
in float fHeight;

out vec4 FragColor;

void main()
{
    float coverage = 1.0;  // the skin (h = 0) is opaque
    if (fHeight > 0.0) {
        coverage = fur_strand(fUV * Density, fHeight, StrandRadius, MinLength, 3u);
        if (coverage <= 0.0) {
            discard;
        }
    }
    vec3 n = normalize(fNormal);
    vec3 colour = fur_color(fModel, fHeight, FurColor, SpotColor, TipTint, SpotFrequency, 4u);
    vec3 l = normalize(LightPos - fWorld);
    vec3 v = normalize(CameraPosition - fWorld);
    vec3 shaded = fur_shade(colour, normalize(fTangent), n, l, v, fHeight, RootShade, Shininess);
    FragColor = vec4(shaded, coverage);
}
