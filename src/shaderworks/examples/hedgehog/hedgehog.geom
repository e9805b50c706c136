#version 330 core
// Hedgehog plot (lecture slide 91): each triangle becomes line segments of length
// NormalLength, one from every corner along its vertex normal and one from the centroid
// along the face normal. Shared corners are drawn once per triangle that uses them.
#include <shaderworks/geometry/triangle_centroid.glsl>
#include <shaderworks/geometry/face_normal.glsl>

layout(triangles) in;
layout(line_strip, max_vertices = 8) out;   // 3 vertex-normal lines + 1 face-normal line

uniform mat4 ViewProjectionMatrix;
uniform float NormalLength;        // @ui min=0 max=0.5 step=0.005 default=0.15 label="L"
uniform bool ShowVertexNormals;    // @ui default=true
uniform bool ShowFaceNormals;      // @ui default=true
uniform vec4 VertexNormalColor;    // @ui color default=#ffd23fff
uniform vec4 FaceNormalColor;      // @ui color default=#ff4fa3ff

in vec3 vWorld[];
in vec3 vWorldNormal[];

out vec3 gWorld;    // line endpoints, world space
out vec4 gColor;

void emit_line(vec3 from, vec3 to, vec4 colour)
{
    gColor = colour;
    gWorld = from;
    gl_Position = ViewProjectionMatrix * vec4(from, 1.0);
    EmitVertex();
    gWorld = to;
    gl_Position = ViewProjectionMatrix * vec4(to, 1.0);
    EmitVertex();
    EndPrimitive();
}

void main()
{
    if (ShowVertexNormals) {
        for (int i = 0; i < 3; ++i)
            emit_line(vWorld[i], vWorld[i] + NormalLength * normalize(vWorldNormal[i]),
                      VertexNormalColor);
    }
    if (ShowFaceNormals) {
        vec3 centre = triangle_centroid(vWorld[0], vWorld[1], vWorld[2]);
        vec3 normal = face_normal(vWorld[0], vWorld[1], vWorld[2]);
        emit_line(centre, centre + NormalLength * normal, FaceNormalColor);
    }
}
