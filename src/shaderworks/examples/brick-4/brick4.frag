#version 330 core
// brick4 (lecture slide 31): colour variation between bricks from low-frequency noise.
#include <shaderworks/procedural/brick_rel_pos.glsl>
#include <shaderworks/procedural/brick_id.glsl>
#include <shaderworks/lighting/lighting_model.glsl>

uniform vec3 LightPos;              // given in world coord!
uniform vec3 CameraPosition;        // world-space eye, fed by shaderworks
uniform vec2 BrickStepSize;         // @ui min=0.05 max=1 step=0.01 default=0.30,0.15 label="BrickStepSize"
uniform vec2 BrickPercent;          // @ui min=0.5 max=1 step=0.01 default=0.90,0.85 label="BrickPercent"
uniform vec4 BrickColor;            // @ui color default=#b03a2eff
uniform vec4 MortarColor;           // @ui color default=#d9dbd6ff
uniform float Shininess;            // @ui min=1 max=128 step=1 default=24
uniform float ColorVariation;       // @ui min=0 max=1 step=0.01 default=0.2
uniform float VariationFreq;        // @ui min=0.01 max=2 step=0.01 default=0.37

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
    vec2 id = brick_id( aPosition_model.xy, BrickStepSize );

    vec4 base_color;
    if ( any( greaterThan(rel_pos, BrickPercent) ) )
        base_color = MortarColor;
    else  // one noise value per brick: constant within it, varying slowly between bricks
        base_color = BrickColor * ( 1.0 + ColorVariation * noise1( VariationFreq * id ) );

    fragColor = base_color * lightingModel( normal, lightVector, viewVector, Shininess );
}
