// description: the binary search of slide 62 for the point where a ray inside the object
//   leaves it. a = A(0) (inside or on the surface) and b = B(0) (far enough along the ray
//   to be outside), both in camera space; each step projects the midpoint M into the depth
//   map(s) (refraction_inside) and moves A to M while M is inside, B to M once it is out.
//   Returns the midpoint of the last bracket. Exact for a convex object up to
//   |b - a| / 2^(iterations + 1); where the ray leaves and re-enters (a non-convex object,
//   slide 66) the search may settle on any of the crossings.
// use: vec3 refraction_exit_search(vec3 a, vec3 b, mat4 projection, sampler2D back_layer)
// options: #define REFRACTION_ITERATIONS n (5): bisection steps ("ca. 5 iterations suffice");
//   REFRACTION_FRONT_LAYER as for refraction_inside
#ifndef SW_REFRACTION_EXIT_SEARCH
#define SW_REFRACTION_EXIT_SEARCH
#ifndef REFRACTION_ITERATIONS
#define REFRACTION_ITERATIONS 5
#endif
#include <shaderworks/effects/refraction_inside.glsl>
vec3 refraction_exit_search(vec3 a, vec3 b, mat4 projection, sampler2D back_layer)
{
    for (int i = 0; i < REFRACTION_ITERATIONS; ++i) {
        vec3 m = 0.5 * (a + b);
        if (refraction_inside(m, projection, back_layer)) {
            a = m;
        } else {
            b = m;
        }
    }
    return 0.5 * (a + b);
}
#endif
