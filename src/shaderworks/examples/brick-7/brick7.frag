#version 330 core
// brick7 (lecture slide 33): black spots from sparse dot noise.
#include <shaderworks/procedural/brick_rel_pos.glsl>
#include <shaderworks/lighting/lighting_model.glsl>
#include <shaderworks/noise/spot_noise.glsl>

uniform vec3 LightPos;              // given in world coord!
uniform vec3 CameraPosition;        // world-space eye, fed by shaderworks
uniform vec2 BrickStepSize;         // @ui min=0.05 max=1 step=0.01 default=0.30,0.15 label="BrickStepSize"
uniform vec2 BrickPercent;          // @ui min=0.5 max=1 step=0.01 default=0.90,0.85 label="BrickPercent"
uniform vec4 BrickColor;            // @ui color default=#b03a2eff
uniform vec4 MortarColor;           // @ui color default=#d9dbd6ff
uniform float Shininess;            // @ui min=1 max=128 step=1 default=24
uniform float SpotFreq;             // @ui min=1 max=60 step=0.5 default=14
uniform float SpotDensity;          // @ui min=0 max=1 step=0.01 default=0.35
uniform float SpotRadius;           // @ui min=0.02 max=0.5 step=0.01 default=0.22
uniform vec4 SpotColor;             // @ui color default=#151515ff

in vec3 aPosition_model;
in vec3 aNormal_model;
in vec3 aPosition_world;
in vec3 aNormal_world;

out vec4 fragColor;

void main()
{
    vec3 normal = normalize( aNormal_world );
    vec3 lightVector = normalize( LightPos - aPosition_world );
    vec3 viewVector = normalize( CameraPosition - aPosition_world );

    vec2 rel_pos = brick_rel_pos( aPosition_model.xy, BrickStepSize );
    vec4 base_color = any( greaterThan(rel_pos, BrickPercent) ) ? MortarColor : BrickColor;

    float spot = spot_noise( SpotFreq * aPosition_model.xy, SpotDensity, SpotRadius, 0.05, 7u );
    base_color = mix( base_color, SpotColor, spot );

    fragColor = base_color * lightingModel( normal, lightVector, viewVector, Shininess );
}
