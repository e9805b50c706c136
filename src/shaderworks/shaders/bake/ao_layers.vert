// Object-space AO bake, pass 1 (vertex): an orthographic view of the mesh along one
// direction d. Each vertex keeps its height along d (distance towards the viewer), so the
// fragment pass can store the true height of every layer, not a quantised depth.
#version 450 core

layout(location = 0) in vec3 aPosition;

uniform vec3 u_center;   // centre of the view volume (the mesh's bounding-sphere centre)
uniform vec3 u_dir;      // unit direction towards the viewer (the occlusion direction)
uniform vec3 u_right;    // unit, perpendicular to u_dir
uniform vec3 u_up;       // unit, completes the frame
uniform float u_half;    // half the side of the square view, world units
uniform vec2 u_jitter;   // sub-texel shift of the map, in NDC units (decorrelates aliasing)

out float vHeight;

void main()
{
    vec3 rel = aPosition - u_center;
    vHeight = dot(rel, u_dir);
    vec2 xy = vec2(dot(rel, u_right), dot(rel, u_up)) / u_half + u_jitter;
    gl_Position = vec4(xy, 0.0, 1.0);  // z = 0: nothing is ever clipped along d
}
