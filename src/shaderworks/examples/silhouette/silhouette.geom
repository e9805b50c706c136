#version 330 core
// Silhouette rendering, pass 2 (lecture slides 84, 89-90). Input: a triangle with
// adjacency (corners 0, 2, 4; slot 2k+1 is the far corner of the neighbour across the
// edge from corner 2k to corner 2k+2). Output: the triangle's silhouette edges as lines,
// or no geometry at all.
//
// An edge is a silhouette edge when this triangle faces the eye and its neighbour faces
// away: e.n1 > 0 and e.n2 < 0, e the vector from the edge to the eye. Only the
// front-facing side emits an edge, so each one is drawn once. An edge without neighbour
// (a boundary of an open mesh) counts when this triangle faces the eye. Tolerance > 0
// relaxes both signs (cosines), adding near-grazing edges: a thicker silhouette.
#include <shaderworks/geometry/silhouette_edge.glsl>
#include <shaderworks/geometry/adjacency_boundary.glsl>

layout(triangles_adjacency) in;
layout(line_strip, max_vertices = 6) out;   // at most 3 edges

uniform mat4 ViewProjectionMatrix;
uniform vec3 CameraPosition;
uniform float Tolerance;     // @ui min=0 max=0.5 step=0.01 default=0 label="tolerance (cosine)"
uniform float DepthOffset;   // @ui min=0 max=0.01 step=0.0001 default=0.0005 label="pull lines towards the eye (NDC depth)"

in vec3 vWorld[];

out vec3 gWorld;   // edge endpoints, world space (the tests capture these)

void emit_edge(vec3 a, vec3 b)
{
    gWorld = a;
    gl_Position = ViewProjectionMatrix * vec4(a, 1.0);
    gl_Position.z -= DepthOffset * gl_Position.w;   // stay in front of the surface
    EmitVertex();
    gWorld = b;
    gl_Position = ViewProjectionMatrix * vec4(b, 1.0);
    gl_Position.z -= DepthOffset * gl_Position.w;
    EmitVertex();
    EndPrimitive();
}

void main()
{
    vec3 p0 = vWorld[0];
    vec3 n1 = cross(vWorld[2] - p0, vWorld[4] - p0);
    for (int k = 0; k < 3; ++k) {
        vec3 a = vWorld[2 * k];
        vec3 b = vWorld[(2 * k + 2) % 6];
        vec3 far = vWorld[2 * k + 1];
        vec3 e = CameraPosition - a;
        if (adjacency_boundary(far, vWorld[(2 * k + 4) % 6])) {
            // no neighbour: a boundary edge, on the silhouette if this side faces the eye
            if (silhouette_edge(e, n1, -n1, Tolerance))
                emit_edge(a, b);
            continue;
        }
        // the neighbour runs the shared edge the other way round: (b, a, far)
        vec3 n2 = cross(a - b, far - b);
        if (silhouette_edge(e, n1, n2, Tolerance))
            emit_edge(a, b);
    }
}
