#version 330 core
// Pass 2: the hedgehog's spines, unlit.
in vec4 gColor;
out vec4 fragColor;

void main()
{
    fragColor = gColor;
}
