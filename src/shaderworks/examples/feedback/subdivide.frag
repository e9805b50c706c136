#version 330 core
// Flat Phong shading: every triangle of the subdivision shows as a facet.
#include <shaderworks/lighting/lighting_model.glsl>

uniform vec3 LightPos;
uniform vec3 CameraPosition;
uniform mat4 ModelToWorldMatrix;
uniform vec4 SurfaceColor;   // @ui color default=#6fb58aff
uniform float Shininess;     // @ui min=1 max=128 step=1 default=40

in vec3 gPosition;
in vec3 gNormal;

out vec4 fragColor;

void main()
{
    vec3 world = (ModelToWorldMatrix * vec4(gPosition, 1.0)).xyz;
    vec3 normal = normalize(gNormal);
    vec3 lightVector = normalize(LightPos - world);
    vec3 viewVector = normalize(CameraPosition - world);
    fragColor = vec4((SurfaceColor * lightingModel(normal, lightVector, viewVector, Shininess)).rgb, 1.0);
}
