#version 330 core
// brick3 (lecture slides 10-14): bricks and mortar from object-space x/y, times a
// lighting model. The structure and names follow the slides.
#include <shaderworks/procedural/brick_rel_pos.glsl>
#include <shaderworks/lighting/lighting_model.glsl>

uniform vec3 LightPos;              // given in world coord!
uniform vec3 CameraPosition;        // world-space eye, fed by shaderworks
uniform vec2 BrickStepSize;         // @ui min=0.05 max=1 step=0.01 default=0.30,0.15 label="BrickStepSize"
uniform vec2 BrickPercent;          // @ui min=0.5 max=1 step=0.01 default=0.90,0.85 label="BrickPercent"
uniform vec4 BrickColor;            // @ui color default=#b03a2eff
uniform vec4 MortarColor;           // @ui color default=#d9dbd6ff
uniform float Shininess;            // @ui min=1 max=128 step=1 default=24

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

    vec2 rel_pos = brick_rel_pos( aPosition_model.xy, BrickStepSize );   // .... as before ...

    vec4 base_color;
    if ( any( greaterThan(rel_pos, BrickPercent) ) )    // comparison operators for vectors
        base_color = MortarColor;
    else
        base_color = BrickColor;

    fragColor = base_color * lightingModel( normal, lightVector, viewVector, Shininess );
}
