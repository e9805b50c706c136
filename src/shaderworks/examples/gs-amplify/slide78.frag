#version 120
// Lecture slide 78: the colour the geometry shader gave each corner.
void main(void)
{
    gl_FragColor = gl_Color;
}
