// description: SSAO method 2 (lecture slide 55) as a fullscreen pass on a camera-space
//   G-buffer: the pixel's position is the receiver p; R becomes a radius on screen (R's
//   projection at p's depth); SAMPLES pixels inside it (a golden-angle spiral, uniform in
//   area, rotated per pixel in a 4x4 pattern that a 4x4 blur removes) are reprojected to
//   camera-space points q_i, each stands for a disk F_i of radius r_i, whose projection onto
//   p's cosine-weighted hemisphere is accumulated. Writes accessibility (1 = open, as the
//   reference's ambient_occlusion) to r; background pixels (position.w == 0) get 1, and so
//   does every pixel when Radius <= 0 (a shader cannot refuse it: benchmarks/ssao_experiment.py
//   and the reference do, with an error).
//   The slide-56 experiments are the options below (ssao_method2_occluder.glsl,
//   ssao_method2_radius.glsl).
// use: fragment = "<shaderworks/effects/ssao_method2.frag>",
//   inputs = { gPosition = "gbuffer.position", gNormal = "gbuffer.normal" }
//   (rgba32f camera-space position, w = 1 where covered, and unit normal: gbuffer_view.frag)
//   and with HIDDEN = 1 also gBackPosition, gBackNormal: the same of the back faces
//   (a second G-buffer pass with cull = "front").
// options: SAMPLES (16) samples per pixel; SHAPE, CAP_AREA, ORIENT (occluder), RADIUS_MODE
//   (disk radius); HIDDEN 0 (default): only what the viewpoint sees occludes; 1: the back
//   faces at each sample pixel are disks too (a second depth layer); 2: thickness heuristic,
//   a second disk `thickness` behind each sample along the view ray (the far side of a
//   surface of that thickness); ACCUMULATE 0 (default): A = 1 - sum of the occlusions
//   (clamped), 1: A = product of (1 - occlusion) (overlapping disks counted once as
//   independent occluders)
#version 330 core
#ifndef SAMPLES
#define SAMPLES 16
#endif
#ifndef HIDDEN
#define HIDDEN 0
#endif
#ifndef ACCUMULATE
#define ACCUMULATE 0
#endif
#include <shaderworks/effects/ssao_method2_radius.glsl>
#include <shaderworks/effects/ssao_method2_occluder.glsl>

in vec2 uv;

uniform sampler2D gPosition;
uniform sampler2D gNormal;
#if HIDDEN == 1
uniform sampler2D gBackPosition;
uniform sampler2D gBackNormal;
#endif
// the camera's projection alone: ProjectionMatrix would include the view here (a pass
// that does not use CameraMatrix gets the lecture's world-to-clip ProjectionMatrix)
uniform mat4 projection;
uniform float Radius;      // @ui min=0.01 max=4 step=0.01 default=0.5 label="R (neighbourhood)"
uniform float diskRadius;  // @ui min=0.001 max=1 step=0.001 default=0.12 label="disk radius r_i"
uniform float diskScale;   // @ui min=0.1 max=4 step=0.05 default=1 label="footprint scale"
uniform float thickness;   // @ui min=0 max=2 step=0.01 default=0.3 label="assumed thickness"

out vec4 ao;

void accumulate(inout float total, float occlusion)
{
#if ACCUMULATE == 1
    total *= 1.0 - occlusion;
#else
    total += occlusion;
#endif
}

void main()
{
    ivec2 size = textureSize(gPosition, 0);
    ivec2 pixel = ivec2(gl_FragCoord.xy);
    vec4 receiver = texelFetch(gPosition, pixel, 0);
    if (receiver.w == 0.0 || Radius <= 0.0) {
        ao = vec4(1.0);
        return;
    }
    vec3 p = receiver.xyz;
    vec3 n = normalize(texelFetch(gNormal, pixel, 0).xyz);
    // R at p's depth, in pixels (x and y differ when pixels are not square in clip space)
    vec2 screenRadius = 0.5 * Radius * vec2(projection[0][0], projection[1][1])
                        * vec2(size) / max(-p.z, 1e-6);
    float rotation = 6.2831853 * (float((pixel.x & 3) * 4 + (pixel.y & 3)) + 0.5) / 16.0;
#if ACCUMULATE == 1
    float total = 1.0;
#else
    float total = 0.0;
#endif
    for (int i = 0; i < SAMPLES; ++i) {
        float t = (float(i) + 0.5) / float(SAMPLES);
        float angle = float(i) * 2.39996323 + rotation;
        vec2 offset = sqrt(t) * vec2(cos(angle), sin(angle)) * screenRadius;
        ivec2 at = ivec2(floor(gl_FragCoord.xy + offset));
        if (any(lessThan(at, ivec2(0))) || any(greaterThanEqual(at, size)) || at == pixel) {
            continue;
        }
        vec4 sampled = texelFetch(gPosition, at, 0);
        if (sampled.w == 0.0) {
            continue;
        }
        vec3 q = sampled.xyz;
        vec3 nq = normalize(texelFetch(gNormal, at, 0).xyz);
        float r = ssaoMethod2Radius(p, q, nq, Radius, float(SAMPLES), diskRadius, diskScale);
        accumulate(total, ssaoMethod2Occluder(p, n, q, nq, r, Radius));
#if HIDDEN == 1
        vec4 back = texelFetch(gBackPosition, at, 0);
        if (back.w != 0.0) {
            vec3 qb = back.xyz;
            vec3 nb = normalize(texelFetch(gBackNormal, at, 0).xyz);
            float rb = ssaoMethod2Radius(p, qb, nb, Radius, float(SAMPLES), diskRadius, diskScale);
            accumulate(total, ssaoMethod2Occluder(p, n, qb, nb, rb, Radius));
        }
#elif HIDDEN == 2
        vec3 qt = q + normalize(q) * thickness;
        accumulate(total, ssaoMethod2Occluder(p, n, qt, -nq, r, Radius));
#endif
    }
#if ACCUMULATE == 1
    ao = vec4(clamp(total, 0.0, 1.0));
#else
    ao = vec4(1.0 - clamp(total, 0.0, 1.0));
#endif
}
