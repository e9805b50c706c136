#version 330 core
// "Ambient occlusion effect depends on length of occlusion feelers" (lecture slide 53):
// the same mesh, its AO baked with three feeler lengths R (one per colour channel), shown
// mostly as ambient light so the occlusion is what one sees.
#include <shaderworks/lighting/ambient_occlusion_factor.glsl>

uniform vec3 LightPos;
uniform int Feeler;              // 0, 1, 2: which bake (R = 0.1, 0.3, 1.0), set per pass
uniform vec3 BaseColor;          // @ui color default=#e8e4dc
uniform float Ambient;           // @ui min=0 max=1 step=0.01 default=0.8
uniform float DirectShare;       // @ui min=0 max=1 step=0.05 default=1

in vec3 position_world;
in vec3 normal_world;
in vec4 baked;

out vec4 fragColor;

void main()
{
    vec3 n = normalize(normal_world);
    vec3 l = normalize(LightPos - position_world);
    float direct = (1.0 - Ambient) * max(dot(n, l), 0.0);
    float accessibility = baked[Feeler];
    fragColor = vec4(BaseColor * aoLightingFactor(Ambient, direct, accessibility, DirectShare), 1.0);
}
