#version 330 core
// Object-space AO used at run time "as a factor in the lighting model" (lecture slide 52).
// Mode 0: Phong-style lighting without AO; 1: the same with the baked AO as a factor;
// 2: the baked accessibility alone.
#include <shaderworks/lighting/ambient_occlusion_factor.glsl>

uniform vec3 LightPos;
uniform vec3 CameraPosition;
uniform int Mode;                // 0 no AO, 1 AO as a factor, 2 AO only (set per pass)
uniform vec3 BaseColor;          // @ui color default=#d9a441
uniform float Ambient;           // @ui min=0 max=1 step=0.01 default=0.45
uniform float DirectShare;       // @ui min=0 max=1 step=0.05 default=0.5

in vec3 position_world;
in vec3 normal_world;
in vec4 baked;

out vec4 fragColor;

void main()
{
    vec3 n = normalize(normal_world);
    vec3 l = normalize(LightPos - position_world);
    vec3 v = normalize(CameraPosition - position_world);
    float direct = (1.0 - Ambient) * max(dot(n, l), 0.0);
    float specular = direct > 0.0 ? 0.25 * pow(max(dot(reflect(-l, n), v), 0.0), 40.0) : 0.0;
    float accessibility = Mode == 0 ? 1.0 : baked.r;
    vec3 color = BaseColor * aoLightingFactor(Ambient, direct, accessibility, DirectShare)
        + specular * mix(1.0, accessibility, DirectShare);
    fragColor = vec4(Mode == 2 ? vec3(baked.r) : color, 1.0);
}
