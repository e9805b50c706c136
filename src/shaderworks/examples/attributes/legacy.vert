#version 120
// The same, in old GLSL (lecture slide 5): attribute / varying, and the fixed-function
// matrices gl_ModelViewMatrix, gl_NormalMatrix, gl_ProjectionMatrix (shaderworks feeds them).
attribute vec3 vertex_modelSpace;
attribute vec3 normal_modelSpace;

varying vec4 position_camSpace;
varying vec3 normal_camSpace;
varying vec4 color;

void main()
{
    position_camSpace = gl_ModelViewMatrix * vec4(vertex_modelSpace, 1.0);
    normal_camSpace = gl_NormalMatrix * normal_modelSpace;
    color = vec4(0.5 + 0.5 * normal_modelSpace, 1.0);
    gl_Position = gl_ProjectionMatrix * position_camSpace;
}
