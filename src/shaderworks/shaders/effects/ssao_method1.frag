// description: SSAO method 1 of the lecture (slide 54): sample points in the hemisphere of
//   radius Radius about the receiver's normal, each projected to the screen and checked
//   against the z-buffer from the viewpoint: a point behind the visible surface there is
//   occluded, if that surface passes the range check and, with Thickness > 0, the point
//   lies less than Thickness behind it (surfaces as slabs of that thickness instead of
//   infinitely thick). Output: accessibility, 1 - the occluded fraction (1 = open, as the
//   reference), before the blur pass.
//   Kernel: SAMPLES points, Hammersley directions (cosine-weighted) at distances
//   mix(NEAREST, 1, base-3 radical inverse of i + 1) * Radius, turned per pixel by the 4x4
//   noise texture (noise_rotation). Range check RANGE: 2 (default) the visible surface's
//   depth within Radius of the receiver's, 1 its distance within Radius, 0 none (the
//   depth buffer as infinitely thick: everything behind the nearest surface occluded).
// use: a fullscreen pass with inputs gPosition, gNormal, gDepth (the G-buffer) and noiseTex;
//   defines SAMPLES (default 16), RANGE, NEAREST (0..1, default 0); uniforms Radius (> 0),
//   Thickness (0 = infinite)
#version 330 core
#include <shaderworks/effects/hammersley.glsl>
#include <shaderworks/effects/hemisphere_point.glsl>
#include <shaderworks/effects/noise_rotation.glsl>
#include <shaderworks/effects/view_position_from_depth.glsl>
#include <shaderworks/effects/view_to_uv.glsl>

#ifndef SAMPLES
#define SAMPLES 16
#endif
#ifndef RANGE
#define RANGE 2
#endif
#ifndef NEAREST
#define NEAREST 0.0
#endif

in vec2 uv;

uniform sampler2D gPosition;
uniform sampler2D gNormal;
uniform sampler2D gDepth;
uniform sampler2D noiseTex;
// the camera's projection alone (LearnOpenGL's name): in a pass that does not use
// CameraMatrix, shaderworks' ProjectionMatrix is world-to-clip (the lecture's convention)
uniform mat4 projection;
uniform mat4 InverseProjectionMatrix;
uniform float Radius;     // @ui min=0.05 max=2 step=0.05 default=0.5 label="feeler length R"
uniform float Thickness;  // @ui min=0 max=2 step=0.05 default=0 label="thickness (0 = infinite)"

out vec4 ao;

void main() {
    ivec2 pixel = ivec2(gl_FragCoord.xy);
    vec4 p4 = texelFetch(gPosition, pixel, 0);
    if (p4.w == 0.0) {  // background: nothing to occlude
        ao = vec4(1.0);
        return;
    }
    vec3 p = p4.xyz;
    vec3 n = normalize(texelFetch(gNormal, pixel, 0).xyz);
    if (dot(n, p) > 0.0) {
        n = -n;  // a back face: its open side is the one facing the camera
    }
    mat3 frame = noise_rotation(noiseTex, gl_FragCoord.xy, n);
    vec2 size = vec2(textureSize(gDepth, 0));

    // start the points off the surface by a little, against self-occlusion of facets
    vec3 origin = p + n * (1e-3 * Radius);
    int occluded = 0;
    for (int i = 0; i < SAMPLES; ++i) {
        vec2 u = hammersley(uint(i), uint(SAMPLES));
        // distance: the base-3 radical inverse, independent of both kernel coordinates
        float d = 0.0;
        float f = 1.0 / 3.0;
        for (int k = i + 1; k > 0; k /= 3) {
            d += f * float(k % 3);
            f /= 3.0;
        }
        vec3 q = origin + frame * hemisphere_point(u, mix(NEAREST, 1.0, d) * Radius);
        vec3 s = view_to_uv(q, projection);
        if (any(lessThan(s.xy, vec2(0.0))) || any(greaterThanEqual(s.xy, vec2(1.0)))) {
            continue;  // off screen: no information, counted open
        }
        float depth = texelFetch(gDepth, ivec2(s.xy * size), 0).r;
        if (depth >= 1.0) {
            continue;  // background in front of nothing
        }
        vec3 visible = view_position_from_depth(s.xy, depth, InverseProjectionMatrix);
        bool behind = visible.z > q.z;  // the camera looks down -z: larger z is nearer
#if RANGE == 1
        bool inRange = distance(visible, p) < Radius;
#elif RANGE == 2
        bool inRange = abs(visible.z - p.z) < Radius;
#else
        bool inRange = true;
#endif
        bool thin = Thickness <= 0.0 || visible.z - q.z < Thickness;
        if (behind && inRange && thin) {
            ++occluded;
        }
    }
    ao = vec4(1.0 - float(occluded) / float(SAMPLES));
}
