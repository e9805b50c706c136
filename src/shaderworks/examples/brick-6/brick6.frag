#version 330 core
// brick6, "Fragment Shader for wavy brick borders" (lecture slide 32).
#include <shaderworks/lighting/lighting_model.glsl>

uniform vec3 LightPos;              // given in world coord!
uniform vec3 CameraPosition;        // world-space eye, fed by shaderworks
uniform vec2 BrickStepSize;         // @ui min=0.05 max=1 step=0.01 default=0.30,0.15 label="BrickStepSize"
uniform vec2 BrickPercent;          // @ui min=0.5 max=1 step=0.01 default=0.90,0.85 label="BrickPercent"
uniform vec4 BrickColor;            // @ui color default=#b03a2eff
uniform vec4 MortarColor;           // @ui color default=#d9dbd6ff
uniform float Shininess;            // @ui min=1 max=128 step=1 default=24
uniform float border_freq;          // @ui min=0 max=40 step=0.5 default=12
uniform float border_amp;           // @ui min=0 max=0.2 step=0.005 default=0.06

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

    vec2 rel_pos = aPosition_model.xy / BrickStepSize;    // same as before
    if ( mod(abs(rel_pos.y), 2.0) > 1.0 )                 // shifting of odd rows
        rel_pos.x += 0.5;
    rel_pos = fract( rel_pos );                           // dito

    // make border of bricks noisy by shifting coords
    rel_pos += border_amp * noise2( border_freq * aPosition_model );

    bool outside_brick = any( greaterThan(rel_pos, BrickPercent) ) ||
                         any( lessThan(rel_pos, vec2(0.0)      ) );
    vec4 base_color = outside_brick ? MortarColor : BrickColor;

    fragColor = base_color * lightingModel( normal, lightVector, viewVector, Shininess );
}
