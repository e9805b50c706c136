#version 330 core
// description: refraction through a transparent object (slides 59-67), drawn on its front
//   faces. At the entry point the view ray refracts by Snell's law (n1 = 1, n2 = IOR); the
//   exit point is found by the binary search of slide 62 in the back-face layer
//   (refraction_exit_search, between A(0) = entry and B(0) = entry + SearchLength * t); the
//   exit normal is read from the same layer, the ray refracts again and looks the
//   environment up. Total internal reflection at the exit reflects the ray inside: with
//   REFRACTION_BOUNCES = k > 0 (slide 67) it searches again, up to k times (reading a front-
//   face layer too, since a reflected ray may leave towards the eye); with k = 0 the
//   reflected direction is looked up instead. The entry's Fresnel reflectance mixes in the
//   mirror image.
// options: REFRACTION_ITERATIONS (5) bisection steps per search; REFRACTION_BOUNCES (0)
//   internal reflections followed; REFRACTION_FRESNEL 1 exact dielectric (default) |
//   0 Schlick.
// outputs: Color; Exit (world exit direction, w = 1 when the ray leaves the object, 0 when
//   it is still inside after the last allowed reflection); Info (Fresnel reflectance at the
//   entry, internal reflections met, path length inside, 1 = object).
#ifndef REFRACTION_BOUNCES
#define REFRACTION_BOUNCES 0
#endif
#ifndef REFRACTION_FRESNEL
#define REFRACTION_FRESNEL 1
#endif
uniform sampler2D BackLayer;   // refraction_surface.frag of the back faces
#if REFRACTION_BOUNCES > 0
uniform sampler2D FrontLayer;  // ... and of the front faces
#define REFRACTION_FRONT_LAYER FrontLayer
#endif
#include <shaderworks/effects/refraction_exit_search.glsl>
#include <shaderworks/effects/view_to_uv.glsl>
#include <shaderworks/effects/refraction_fresnel_exact.glsl>
#include <shaderworks/effects/refraction_fresnel_schlick.glsl>

uniform samplerCube Environment;
uniform mat4 ProjectionMatrix;
uniform mat4 CameraToWorldMatrix;
uniform float IOR;           // @ui min=1.0 max=2.5 step=0.01 default=1.5 label="Index of refraction n2"
uniform float SearchLength;  // @ui min=0.1 max=8 step=0.05 default=2.0 label="Search length |B(0) - A(0)|: at least the longest chord"

in vec3 viewPosition;
in vec3 viewNormal;
layout(location = 0) out vec4 Color;
layout(location = 1) out vec4 Exit;
layout(location = 2) out vec4 Info;

// The outward normal of the surface the search ended on (camera space).
vec3 exit_normal(vec3 q, vec3 d)
{
    vec2 uv = view_to_uv(q, ProjectionMatrix).xy;
    vec4 back = refraction_layer_sample(BackLayer, uv);
    vec3 n = back.xyz;
#if REFRACTION_BOUNCES > 0
    // a reflected ray may end on the front faces: take the layer nearer in depth
    vec4 front = refraction_layer_sample(FrontLayer, uv);
    if (front.w > 0.0 && (back.w <= 0.0 || abs(-q.z - front.w) < abs(-q.z - back.w))) {
        n = front.xyz;
    }
#endif
    if (dot(n, n) == 0.0) return d;  // off the maps: let the ray pass straight on
    n = normalize(n);
    return dot(n, d) < 0.0 ? -n : n;  // outward along the ray, as a closed mesh has it
}

vec3 environment(vec3 camera_direction)
{
    return texture(Environment, mat3(CameraToWorldMatrix) * camera_direction).rgb;
}

void main()
{
    vec3 p = viewPosition;
    vec3 v = normalize(p);  // from the eye, at the camera-space origin
    vec3 n = normalize(viewNormal);
    float cos_i = dot(-v, n);
#if REFRACTION_FRESNEL == 0
    float fresnel = refraction_fresnel_schlick(cos_i, 1.0, IOR);
#else
    float fresnel = refraction_fresnel_exact(cos_i, 1.0, IOR);
#endif
    vec3 d = refract(v, n, 1.0 / IOR);
    if (dot(d, d) == 0.0) d = v;  // a normal facing away (silhouette): no bend
    float path = 0.0;
    float reflections = 0.0;
    bool leaves = false;
    vec3 outgoing = d;
    for (int bounce = 0; bounce <= REFRACTION_BOUNCES; ++bounce) {
        vec3 q = refraction_exit_search(p, p + SearchLength * d, ProjectionMatrix, BackLayer);
        path += distance(p, q);
        vec3 n_out = exit_normal(q, d);
        vec3 t = refract(d, -n_out, IOR);
        p = q;
        if (dot(t, t) > 0.0) {
            outgoing = t;
            leaves = true;
            break;
        }
        d = reflect(d, n_out);  // total internal reflection
        reflections += 1.0;
        outgoing = d;
    }
    vec3 color = mix(environment(outgoing), environment(reflect(v, n)), fresnel);
    Color = vec4(color, 1.0);
    Exit = vec4(mat3(CameraToWorldMatrix) * outgoing, leaves ? 1.0 : 0.0);
    Info = vec4(fresnel, reflections, path, 1.0);
}
