#version 330 core
// Four views of the same G-buffer (slide 58: SSAO beside the truth), 2x2:
//   top left      the tutorial SSAO, 64 samples (the common baseline)
//   top right     the ray-traced reference (1024 cosine rays per pixel, the same view and R)
//   bottom left   the horizon-based SSAO, 16 samples
//   bottom right  tutorial - reference: red where the SSAO is darker, blue where lighter
in vec2 uv;

uniform sampler2D gPosition;
uniform sampler2D tutorialAO;
uniform sampler2D horizonAO;
uniform sampler2D referenceAO;  // precomputed (benchmarks/ao_scenes/make_example_reference.py)

out vec4 fragColor;

void main() {
    vec2 quadrant = floor(uv * 2.0);     // (0, 1) = top left in GL's bottom-up uv
    vec2 local = fract(uv * 2.0);
    ivec2 size = textureSize(gPosition, 0);
    ivec2 pixel = min(ivec2(local * vec2(size)), size - 1);
    if (texelFetch(gPosition, pixel, 0).w == 0.0) {
        fragColor = vec4(0.18, 0.2, 0.24, 1.0);
        return;
    }
    float tutorial = texelFetch(tutorialAO, pixel, 0).r;
    float reference = texture(referenceAO, local).r;
    float value;
    if (quadrant == vec2(0.0, 1.0)) {
        value = tutorial;
    } else if (quadrant == vec2(1.0, 1.0)) {
        value = reference;
    } else if (quadrant == vec2(0.0, 0.0)) {
        value = texelFetch(horizonAO, pixel, 0).r;
    } else {
        float d = clamp((tutorial - reference) * 3.0, -1.0, 1.0);
        vec3 towards = d < 0.0 ? vec3(0.85, 0.15, 0.1) : vec3(0.1, 0.3, 0.9);
        fragColor = vec4(mix(vec3(1.0), towards, abs(d)), 1.0);
        return;
    }
    fragColor = vec4(vec3(value), 1.0);
}
