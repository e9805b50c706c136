#version 330 core
// Pass the model-space position through: the geometry shader subdivides in model space,
// so what transform feedback captures can be drawn (or subdivided) again as a mesh.
layout(location = 0) in vec3 vPosition;

out vec3 vModel;

void main()
{
    vModel = vPosition;
    gl_Position = vec4(vPosition, 1.0);
}
