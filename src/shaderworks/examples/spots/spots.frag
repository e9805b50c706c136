#version 330 core
// Sparse dot (spot) noise (lecture slides 33-34) with the slide's two challenges solved:
// the grid does not show at high density (left: the lecture's one dot per cell, clipped at
// the cell border, whose grid shows; right: a Poisson number of dots per cell drawn
// wherever they reach), and the dots get per-fragment Phong lighting as raised bumps.
#include <shaderworks/noise/spot_noise.glsl>

uniform vec3 LightPos;
uniform vec3 CameraPosition;
uniform float SpotFreq;         // @ui min=1 max=40 step=0.5 default=9
uniform float Density;          // @ui min=0 max=1.5 step=0.01 default=0.9
uniform float Radius;           // @ui min=0.05 max=0.9 step=0.01 default=0.45
uniform float BumpHeight;       // @ui min=0 max=2 step=0.05 default=0.8
uniform vec3 GroundColor;       // @ui color default=#e8dcc0
uniform vec3 SpotColor;         // @ui color default=#2b2b33

in vec3 position_model;
in vec3 position_world;
in vec3 normal_world;
out vec4 fragColor;

float spots(vec2 p) { return spot_noise(SpotFreq * p, Density, Radius, 0.35, 13u); }

void main()
{
    vec2 p = position_model.xy;
    float s = spots(p);
    // the dots as a height field: its gradient tilts the normal (per-fragment lighting)
    const float h = 1e-3;
    vec2 slope = vec2(spots(p + vec2(h, 0.0)) - spots(p - vec2(h, 0.0)),
                      spots(p + vec2(0.0, h)) - spots(p - vec2(0.0, h))) / (2.0 * h);
    vec3 n = normalize(normalize(normal_world) - vec3(BumpHeight / SpotFreq * slope, 0.0));
    vec3 l = normalize(LightPos - position_world);
    vec3 v = normalize(CameraPosition - position_world);
    float diffuse = max(dot(n, l), 0.0);
    float specular = diffuse > 0.0 ? pow(max(dot(reflect(-l, n), v), 0.0), 40.0) : 0.0;
    vec3 albedo = mix(GroundColor, SpotColor, s);
    fragColor = vec4(albedo * (0.15 + 0.85 * diffuse) + 0.35 * specular, 1.0);
}
