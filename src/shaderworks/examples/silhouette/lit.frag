#version 330 core
// Pass 1: render the geometry regularly (slide 90), Phong-lit.
#include <shaderworks/lighting/lighting_model.glsl>

uniform vec3 LightPos;
uniform vec3 CameraPosition;
uniform vec4 SurfaceColor;   // @ui color default=#c9a66bff
uniform float Shininess;     // @ui min=1 max=128 step=1 default=24

in vec3 aPosition_world;
in vec3 aNormal_world;

out vec4 fragColor;

void main()
{
    vec3 normal = normalize(aNormal_world);
    vec3 lightVector = normalize(LightPos - aPosition_world);
    vec3 viewVector = normalize(CameraPosition - aPosition_world);
    fragColor = vec4((SurfaceColor * lightingModel(normal, lightVector, viewVector, Shininess)).rgb, 1.0);
}
