// description: the common tutorial SSAO (the LearnOpenGL chapter's algorithm, rewritten for
//   this project): a kernel of SAMPLES points in the normal-oriented hemisphere, random in
//   the unit hemisphere then scaled by lerp(0.1, 1, (i / SAMPLES)^2) towards the centre;
//   turned by a 4x4 noise texture (Gram-Schmidt); a point is occluded when the G-buffer's
//   view-space z at its projection lies in front of it by more than Bias; the range check
//   smoothstep(0, 1, Radius / |p.z - scene z|) fades far occluders. Output 1 - occlusion /
//   SAMPLES, blurred by a 4x4 box after. The kernel's random numbers come from pcg3d of the
//   sample index (the same kernel for every pixel, as the tutorial's uniform array).
// use: a fullscreen pass with inputs gPosition, gNormal, noiseTex; defines SAMPLES
//   (default 64); uniforms Radius (> 0), Bias (default 0.025 in the tutorial)
#version 330 core
#include <shaderworks/hash/pcg3d.glsl>
#include <shaderworks/effects/noise_rotation.glsl>

#ifndef SAMPLES
#define SAMPLES 64
#endif

in vec2 uv;

uniform sampler2D gPosition;
uniform sampler2D gNormal;
uniform sampler2D noiseTex;
// the camera's projection alone (LearnOpenGL's name): in a pass that does not use
// CameraMatrix, shaderworks' ProjectionMatrix is world-to-clip (the lecture's convention)
uniform mat4 projection;
uniform float Radius;  // @ui min=0.05 max=2 step=0.05 default=0.5 label="feeler length R"
uniform float Bias;    // @ui min=0 max=0.1 step=0.005 default=0.025

out vec4 ao;

vec3 kernel_point(int i) {
    vec3 r = vec3(pcg3d(uvec3(uint(i), 7u, 1234u))) * (1.0 / 4294967296.0);
    vec3 k = normalize(vec3(r.xy * 2.0 - 1.0, r.z));
    float scale = float(i) / float(SAMPLES);
    scale = mix(0.1, 1.0, scale * scale);
    // a second draw for the length inside the hemisphere
    float len = float(pcg3d(uvec3(uint(i), 99u, 4321u)).x) * (1.0 / 4294967296.0);
    return k * len * scale;
}

void main() {
    vec4 p4 = texelFetch(gPosition, ivec2(gl_FragCoord.xy), 0);
    if (p4.w == 0.0) {
        ao = vec4(1.0);
        return;
    }
    vec3 p = p4.xyz;
    vec3 n = normalize(texelFetch(gNormal, ivec2(gl_FragCoord.xy), 0).xyz);
    mat3 tbn = noise_rotation(noiseTex, gl_FragCoord.xy, n);
    vec2 size = vec2(textureSize(gPosition, 0));
    float occlusion = 0.0;
    for (int i = 0; i < SAMPLES; ++i) {
        vec3 q = p + tbn * kernel_point(i) * Radius;
        vec4 clip = projection * vec4(q, 1.0);
        vec2 quv = clip.xy / clip.w * 0.5 + 0.5;
        // the tutorial's G-buffer samples nearest, clamped to the edge
        ivec2 texel = clamp(ivec2(quv * size), ivec2(0), ivec2(size) - 1);
        float sceneZ = texelFetch(gPosition, texel, 0).z;
        float range = smoothstep(0.0, 1.0, Radius / abs(p.z - sceneZ));
        occlusion += (sceneZ >= q.z + Bias ? 1.0 : 0.0) * range;
    }
    ao = vec4(1.0 - occlusion / float(SAMPLES));
}
