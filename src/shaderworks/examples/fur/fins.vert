#version 330 core
// Fins (slides 83-84), vertex stage: every vertex with its hair's root and tip (h = 1),
// both in world space, for the geometry shader to stand a fin on silhouette edges.
#include <shaderworks/fur/fur_length.glsl>
#include <shaderworks/fur/fur_comb.glsl>
#include <shaderworks/fur/fur_offset.glsl>

uniform mat4 ModelToWorldMatrix;
uniform mat4 WorldToModelMatrix;
uniform mat3 ModelNormalMatrix;

// the same hair as fur.vert (same names, same defaults)
uniform float FurLength;        // @ui min=0 max=0.4 step=0.005 default=0.12
uniform float LengthVariation;  // @ui min=0 max=1 step=0.01 default=0.55
uniform float LengthFrequency;  // @ui min=0.5 max=16 step=0.1 default=4.0
uniform vec3 Gravity;           // @ui min=-1 max=1 step=0.01 default=0,-1,0 label="Pull (world)"
uniform float Bend;             // @ui min=0 max=2 step=0.01 default=0.55
uniform float Swirl;            // @ui min=0 max=3.1416 step=0.01 default=1.1
uniform float SwirlFrequency;   // @ui min=0.5 max=16 step=0.1 default=2.5

layout(location = 0) in vec3 vPosition;
layout(location = 1) in vec3 vNormal;
layout(location = 2) in vec2 vTexCoord;

out vec3 gRoot;     // world
out vec3 gTip;      // world
out vec3 gNormal;   // world
out vec3 gModel;

void main()
{
    vec3 n = normalize(vNormal);
    float len = fur_length(vPosition, FurLength, LengthVariation, LengthFrequency, 1u);
    vec3 pull = mat3(WorldToModelMatrix) * Gravity;
    vec3 comb = fur_comb(vPosition, n, pull, Swirl, SwirlFrequency, 2u);
    gRoot = (ModelToWorldMatrix * vec4(vPosition, 1.0)).xyz;
    gTip = (ModelToWorldMatrix * vec4(fur_offset(vPosition, n, comb, len, Bend, 1.0), 1.0)).xyz;
    gNormal = ModelNormalMatrix * n;
    gModel = vPosition;
    gl_Position = vec4(gRoot, 1.0);  // unused: the geometry shader projects
}
