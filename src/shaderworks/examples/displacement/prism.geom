#version 330 core
// Displacement mapping (slide 80): "geometry shader extrudes prism at each face". The
// prism over a triangle (a, b, c) of the coarse mesh is the triangle swept Height along its
// face normal; it holds every point of the displaced surface above that face. Only the
// prism faces that look at the eye are emitted (the ray enters the prism through them), so
// each covered pixel runs the fragment shader's ray cast once per prism on its way.
//
// Output budget: top 3 + bottom 3 + 3 sides x 4 = 18 vertices of 4 + 3 + 9 = 16 components
// (gl_Position, PrismPoint, the three flat corners) = 288, within 1024.
layout(triangles) in;
layout(triangle_strip, max_vertices = 18) out;

uniform mat4 ModelToWorldMatrix;
uniform mat4 WorldToModelMatrix;
uniform mat4 ViewProjectionMatrix;
uniform vec3 CameraPosition;
uniform float Height;           // @ui min=0 max=0.5 step=0.005 default=0.25

in vec3 gModel[];

out vec3 PrismPoint;            // model space point on the prism face
flat out vec3 PrismA;           // the base triangle, model space
flat out vec3 PrismB;
flat out vec3 PrismC;

vec3 eye_model;

void vertex(vec3 p)
{
    PrismPoint = p;
    PrismA = gModel[0];
    PrismB = gModel[1];
    PrismC = gModel[2];
    gl_Position = ViewProjectionMatrix * (ModelToWorldMatrix * vec4(p, 1.0));
    EmitVertex();
}

// a face with outward normal `outward` through `point` faces the eye
bool facing(vec3 point, vec3 outward)
{
    return dot(eye_model - point, outward) > 0.0;
}

void main()
{
    eye_model = (WorldToModelMatrix * vec4(CameraPosition, 1.0)).xyz;
    vec3 a = gModel[0];
    vec3 b = gModel[1];
    vec3 c = gModel[2];
    vec3 n = normalize(cross(b - a, c - a));
    vec3 up = Height * n;
    if (facing(a + up, n)) {  // top
        vertex(a + up);
        vertex(b + up);
        vertex(c + up);
        EndPrimitive();
    }
    if (facing(a, -n)) {  // bottom (seen from below)
        vertex(a);
        vertex(c);
        vertex(b);
        EndPrimitive();
    }
    vec3 corners[3] = vec3[3](a, b, c);
    for (int k = 0; k < 3; ++k) {
        vec3 p = corners[k];
        vec3 q = corners[(k + 1) % 3];
        if (facing(p, cross(q - p, n))) {
            vertex(p);
            vertex(q);
            vertex(p + up);
            vertex(q + up);
            EndPrimitive();
        }
    }
}
