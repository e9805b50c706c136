#version 330 core
// Passing vertex attributes down the pipeline, the modern way (lecture slide 3).
// The slide declares a struct per stage; GLSL matches stage interfaces by name, so the
// struct becomes an interface block: blocks match by their block name (VertexAttributes)
// while each stage keeps its own instance name (vertexOut here, frag in the fragment shader).
uniform mat4 ModelViewMatrix;
uniform mat4 ProjectionMatrix;
uniform mat3 NormalMatrix;

in vec3 vertex_modelSpace;
in vec3 normal_modelSpace;

out VertexAttributes
{
    vec4 position_camSpace;
    vec3 normal_camSpace;
    vec4 color;
} vertexOut;

void main()
{
    vertexOut.position_camSpace = ModelViewMatrix * vec4(vertex_modelSpace, 1.0);
    vertexOut.normal_camSpace = NormalMatrix * normal_modelSpace;
    vertexOut.color = vec4(0.5 + 0.5 * normal_modelSpace, 1.0);   // colour from the normal
    gl_Position = ProjectionMatrix * vertexOut.position_camSpace;
}
