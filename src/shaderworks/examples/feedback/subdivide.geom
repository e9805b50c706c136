#version 330 core
// One subdivision step per level: each triangle (a, b, c) becomes four through its edge
// midpoints, children in the order (a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca).
// ProjectToSphere moves every new vertex onto the sphere of radius Radius about the
// origin, which turns an icosahedron into a geodesic sphere.
//
// LEVELS (a define: 0, 1 or 2) is how many steps one invocation takes. Transform feedback
// can take the steps instead: capture gPosition at LEVELS = 1 and draw the capture again
// with the same shader, 1 -> 4 -> 16 triangles per input (see feedback.py; the tests check
// that this gives exactly what LEVELS = 2 gives in a single pass).
#ifndef LEVELS
#define LEVELS 1
#endif
#if LEVELS == 0
#define MAX_VERTICES 3
#elif LEVELS == 1
#define MAX_VERTICES 12
#else
#define MAX_VERTICES 48
#endif
#include <shaderworks/geometry/face_normal.glsl>

layout(triangles) in;
layout(triangle_strip, max_vertices = MAX_VERTICES) out;

uniform mat4 ModelToWorldMatrix;
uniform mat4 ViewProjectionMatrix;
uniform bool ProjectToSphere;   // @ui default=true
uniform float Radius;           // @ui min=0.1 max=4 step=0.05 default=1

in vec3 vModel[];

out vec3 gPosition;   // model space: what feedback captures and draws again
out vec3 gNormal;     // world-space face normal, for flat shading

vec3 midpoint(vec3 p, vec3 q)
{
    vec3 m = 0.5 * (p + q);
    return ProjectToSphere ? Radius * normalize(m) : m;
}

void emit_triangle(vec3 a, vec3 b, vec3 c)
{
    vec3 wa = (ModelToWorldMatrix * vec4(a, 1.0)).xyz;
    vec3 wb = (ModelToWorldMatrix * vec4(b, 1.0)).xyz;
    vec3 wc = (ModelToWorldMatrix * vec4(c, 1.0)).xyz;
    vec3 normal = face_normal(wa, wb, wc);
    gPosition = a; gNormal = normal; gl_Position = ViewProjectionMatrix * vec4(wa, 1.0);
    EmitVertex();
    gPosition = b; gNormal = normal; gl_Position = ViewProjectionMatrix * vec4(wb, 1.0);
    EmitVertex();
    gPosition = c; gNormal = normal; gl_Position = ViewProjectionMatrix * vec4(wc, 1.0);
    EmitVertex();
    EndPrimitive();
}

// child k (0..3) of the triangle (a, b, c)
void child(vec3 a, vec3 b, vec3 c, int k, out vec3 x, out vec3 y, out vec3 z)
{
    vec3 ab = midpoint(a, b);
    vec3 bc = midpoint(b, c);
    vec3 ca = midpoint(c, a);
    if (k == 0)      { x = a;  y = ab; z = ca; }
    else if (k == 1) { x = ab; y = b;  z = bc; }
    else if (k == 2) { x = ca; y = bc; z = c;  }
    else             { x = ab; y = bc; z = ca; }
}

void main()
{
    vec3 a = vModel[0], b = vModel[1], c = vModel[2];
#if LEVELS == 0
    emit_triangle(a, b, c);
#else
    for (int i = 0; i < 4; ++i) {
        vec3 x, y, z;
        child(a, b, c, i, x, y, z);
#if LEVELS == 1
        emit_triangle(x, y, z);
#else
        for (int j = 0; j < 4; ++j) {
            vec3 u, v, w;
            child(x, y, z, j, u, v, w);
            emit_triangle(u, v, w);
        }
#endif
    }
#endif
}
