#version 330 core
// Shrinking triangles (lecture slide 79): every triangle is scaled about its own centroid
// by Shrink, so gaps open between neighbours. The centroid stays where it was and each
// triangle's area becomes Shrink^2 times the original.
#include <shaderworks/geometry/triangle_centroid.glsl>
#include <shaderworks/geometry/scale_about.glsl>
#include <shaderworks/geometry/face_normal.glsl>

layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

uniform mat4 ViewProjectionMatrix;
uniform float Shrink;   // @ui min=0 max=1 step=0.01 default=0.7 label="shrink factor s"

in vec3 vWorld[];

out vec3 gWorld;        // the shrunk corner, world space
out vec3 gNormal;       // the face normal: flat shading shows each triangle as one facet

void main()
{
    vec3 centre = triangle_centroid(vWorld[0], vWorld[1], vWorld[2]);
    vec3 normal = face_normal(vWorld[0], vWorld[1], vWorld[2]);
    for (int i = 0; i < 3; ++i) {
        gWorld = scale_about(vWorld[i], centre, Shrink);
        gNormal = normal;
        gl_Position = ViewProjectionMatrix * vec4(gWorld, 1.0);
        EmitVertex();
    }
    EndPrimitive();
}
