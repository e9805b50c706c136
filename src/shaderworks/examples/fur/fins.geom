#version 330 core
// Fins (slide 84): the geometry shader sees each triangle with its three neighbours
// (GL_TRIANGLES_WITH_ADJACENCY: corners 0, 2, 4; neighbour far corners 1, 3, 5) and stands
// a fin, a quad from the hairs' roots to their tips, on every edge where the triangle faces
// the eye and its neighbour does not: e.n1 > 0 and e.n2 < 0, e from the edge to the eye.
// The other orientation (e.n1 < 0, e.n2 > 0) is the neighbour's job, so each silhouette
// edge gets exactly one fin. A mesh boundary repeats the triangle's own opposite corner in
// the adjacency slot, whose "neighbour" then faces away: a front-facing triangle's
// boundary edges get fins too. The skin and the shells are drawn by their own passes.
//
// Output budget: 3 fins x 4 vertices = 12 vertices of 4 + 2 + 3 + 3 + 3 + 3 + 2 = 20
// components (gl_Position, FinCoord, FinWorld, FinNormal, FinTangent, FinModel, FinEdge):
// 240, within GL_MAX_GEOMETRY_TOTAL_OUTPUT_COMPONENTS (1024 at least).
#include <shaderworks/geometry/silhouette_edge.glsl>

layout(triangles_adjacency) in;
layout(triangle_strip, max_vertices = 12) out;

uniform mat4 ViewProjectionMatrix;
uniform vec3 CameraPosition;
uniform float FinDensity;  // @ui min=8 max=1024 step=1 default=260 label="Fin strands per unit"

in vec3 gRoot[];
in vec3 gTip[];
in vec3 gNormal[];
in vec3 gModel[];

out vec2 FinCoord;              // (strand cells along the edge, relative height)
out vec3 FinWorld;
out vec3 FinNormal;             // the skin's normal along the edge
out vec3 FinTangent;            // the hair's direction, root to tip
out vec3 FinModel;
flat out ivec2 FinEdge;         // (triangle, edge k): edge k runs from corner k to k + 1

void corner(int i, float u, bool tip, int k)
{
    vec3 p = tip ? gTip[i] : gRoot[i];
    FinCoord = vec2(u, tip ? 1.0 : 0.0);
    FinWorld = p;
    FinNormal = gNormal[i];
    FinTangent = gTip[i] - gRoot[i];
    FinModel = gModel[i];
    FinEdge = ivec2(gl_PrimitiveIDIn, k);
    gl_Position = ViewProjectionMatrix * vec4(p, 1.0);
    EmitVertex();
}

void main()
{
    vec3 p0 = gRoot[0];
    vec3 p2 = gRoot[2];
    vec3 p4 = gRoot[4];
    vec3 n1 = cross(p2 - p0, p4 - p0);
    for (int k = 0; k < 3; ++k) {
        int a = 2 * k;
        int b = (2 * k + 2) % 6;
        // the neighbour (b, a, far corner) in its own counter-clockwise order
        vec3 n2 = cross(gRoot[a] - gRoot[b], gRoot[2 * k + 1] - gRoot[b]);
        vec3 e = CameraPosition - gRoot[a];
        if (!silhouette_edge(e, n1, n2, 0.0)) {
            continue;
        }
        float u = FinDensity * distance(gRoot[a], gRoot[b]);
        corner(a, 0.0, false, k);
        corner(b, u, false, k);
        corner(a, 0.0, true, k);
        corner(b, u, true, k);
        EndPrimitive();
    }
}
