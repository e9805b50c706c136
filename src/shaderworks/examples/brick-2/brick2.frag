#version 330 core
// brick2 (lecture slide 10): brick or mortar, by the fragment's object-space x/y.
#include <shaderworks/procedural/brick_rel_pos.glsl>

uniform vec2 BrickStepSize;         // @ui min=0.05 max=1 step=0.01 default=0.30,0.15
uniform vec2 BrickPercent;          // @ui min=0.5 max=1 step=0.01 default=0.90,0.85
uniform vec4 BrickColor;            // @ui color default=#b03a2eff
uniform vec4 MortarColor;           // @ui color default=#d9dbd6ff

in vec3 aPosition_model;
in vec3 aNormal_model;
in vec3 aPosition_world;
in vec3 aNormal_world;

out vec4 fragColor;

void main()
{
    vec2 rel_pos = brick_rel_pos( aPosition_model.xy, BrickStepSize );   // as before
    vec4 base_color;
    if ( any( greaterThan(rel_pos, BrickPercent) ) )    // comparison operators for vectors
        base_color = MortarColor;
    else
        base_color = BrickColor;
    fragColor = base_color;
}
