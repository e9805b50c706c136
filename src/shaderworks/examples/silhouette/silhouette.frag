#version 330 core
// Pass 2: "switch to green colour for all geometry (no lighting)" (slide 90).
uniform vec4 SilhouetteColor;   // @ui color default=#2bff4aff
out vec4 fragColor;

void main()
{
    fragColor = SilhouetteColor;
}
