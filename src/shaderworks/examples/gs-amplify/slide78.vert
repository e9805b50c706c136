#version 120
// Lecture slide 78: pass the point through; the geometry shader builds the triangle.
void main(void)
{
    gl_Position = gl_ModelViewProjectionMatrix * gl_Vertex;
}
