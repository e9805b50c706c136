#version 330 core
// Displacement mapping (slide 80), vertex stage: hands the coarse mesh's model-space
// corners to the geometry shader, which builds the prisms.
layout(location = 0) in vec3 vPosition;

out vec3 gModel;

void main()
{
    gModel = vPosition;
    gl_Position = vec4(vPosition, 1.0);  // unused: the geometry shader projects
}
