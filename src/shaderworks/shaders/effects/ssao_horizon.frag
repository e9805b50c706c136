// description: horizon-based ambient occlusion in the manner of GTAO (Jimenez et al. 2016),
//   what current engines use: per pixel SLICES screen-space directions (turned by the 4x4
//   noise); along each, both ways, STEPS taps of the G-buffer within the screen-space
//   size of Radius find the highest horizon (the largest cosine to the view vector) among
//   points closer than Radius to the receiver; the visible arc between the two horizons,
//   clamped to the normal's hemisphere, is integrated with the cosine weight in closed
//   form and weighted by the length of the normal projected onto the slice. The mean over
//   slices estimates the accessibility (1/pi) * integral of v (n . w) dw (1 = open).
//   SAMPLES taps in all (default 16): SLICES = 2 up to 16 samples, else 4; STEPS =
//   SAMPLES / (2 SLICES). With THICKNESS (a define, 0..1, default 0 = off) a tap below the
//   current horizon pulls it back down by that fraction: GTAO's thickness heuristic, so
//   thin occluders do not hide everything behind them. REACH (default 1) scales the
//   distance within which a tap counts as an occluder (1: exactly the feelers' R).
// use: a fullscreen pass with inputs gPosition, gNormal, noiseTex; defines SAMPLES,
//   THICKNESS; uniform Radius (> 0)
#version 330 core

#ifndef SAMPLES
#define SAMPLES 16
#endif
#if SAMPLES <= 16
#define SLICES 2
#else
#define SLICES 4
#endif
#define STEPS ((SAMPLES + 2 * SLICES - 1) / (2 * SLICES))
#ifndef REACH
#define REACH 1.0
#endif
#ifndef THICKNESS
#define THICKNESS 0.0
#endif

in vec2 uv;

uniform sampler2D gPosition;
uniform sampler2D gNormal;
uniform sampler2D noiseTex;
// the camera's projection alone (LearnOpenGL's name): in a pass that does not use
// CameraMatrix, shaderworks' ProjectionMatrix is world-to-clip (the lecture's convention)
uniform mat4 projection;
uniform float Radius;  // @ui min=0.05 max=2 step=0.05 default=0.5 label="feeler length R"

out vec4 ao;

const float PI = 3.14159265358979;
const float HALF_PI = 1.57079632679490;

// the cosine-weighted integral over the arc from the normal's angle n to the horizon h
// (one side of the slice), as GTAO writes it: 1/4 (-cos(2h - n) + cos n + 2 h sin n)
float arc(float h, float n) {
    return 0.25 * (-cos(2.0 * h - n) + cos(n) + 2.0 * h * sin(n));
}

void main() {
    ivec2 pixel = ivec2(gl_FragCoord.xy);
    vec4 p4 = texelFetch(gPosition, pixel, 0);
    if (p4.w == 0.0) {
        ao = vec4(1.0);
        return;
    }
    vec3 p = p4.xyz;
    vec3 n = normalize(texelFetch(gNormal, pixel, 0).xyz);
    vec3 v = normalize(-p);
    if (dot(n, v) < 0.0) {
        n = -n;  // a back face: its open side faces the camera
    }
    ivec2 size = textureSize(gPosition, 0);
    // Radius in pixels at the receiver's depth
    float radiusPixels = Radius * projection[1][1] * 0.5 * float(size.y) / -p.z;
    if (radiusPixels < 1.0) {
        ao = vec4(1.0);  // R smaller than a pixel: the G-buffer cannot see any occluder
        return;
    }
    float stepPixels = radiusPixels / float(STEPS);
    vec2 noise = texelFetch(noiseTex, pixel % textureSize(noiseTex, 0), 0).xy;

    float visibility = 0.0;
    for (int slice = 0; slice < SLICES; ++slice) {
        float phi = (float(slice) + noise.x) * (PI / float(SLICES));
        vec2 dir = vec2(cos(phi), sin(phi));
        // the slice plane holds v and the screen direction; its frame: v and `side`
        vec3 dir3 = vec3(dir, 0.0);
        vec3 side = normalize(dir3 - v * dot(dir3, v));
        vec3 axis = cross(side, v);
        vec3 np = n - axis * dot(n, axis);
        float npLength = length(np);
        if (npLength < 1e-4) {
            visibility += 0.0;
            continue;
        }
        float cosN = clamp(dot(np, v) / npLength, -1.0, 1.0);
        float angleN = sign(dot(np, side)) * acos(cosN);

        // lowest horizons: the tangent plane's edge on each side
        float lowPlus = cos(angleN + HALF_PI);
        float lowMinus = cos(angleN - HALF_PI);
        float horizonPlus = lowPlus;
        float horizonMinus = lowMinus;
        for (int s = 0; s < STEPS; ++s) {
            float t = (float(s) + noise.y) * stepPixels + 1.0;
            for (int way = 0; way < 2; ++way) {
                float w = way == 0 ? 1.0 : -1.0;
                ivec2 q = ivec2(gl_FragCoord.xy + w * dir * t);
                if (any(lessThan(q, ivec2(0))) || any(greaterThanEqual(q, size))) {
                    continue;
                }
                vec4 s4 = texelFetch(gPosition, q, 0);
                if (s4.w == 0.0) {
                    continue;
                }
                vec3 h = s4.xyz - p;
                float len = length(h);
                if (len >= REACH * Radius || len < 1e-6) {
                    continue;  // beyond the feelers' reach
                }
                float c = dot(h, v) / len;
                if (way == 0) {
                    horizonPlus = c > horizonPlus ? c
                        : mix(horizonPlus, max(c, lowPlus), THICKNESS);
                } else {
                    horizonMinus = c > horizonMinus ? c
                        : mix(horizonMinus, max(c, lowMinus), THICKNESS);
                }
            }
        }
        // horizon angles measured from v towards +side (plus) and -side (minus),
        // clamped to the hemisphere about the projected normal
        float h1 = angleN + min(acos(horizonPlus) - angleN, HALF_PI);
        float h0 = angleN + max(-acos(horizonMinus) - angleN, -HALF_PI);
        visibility += npLength * (arc(h0, angleN) + arc(h1, angleN));
    }
    ao = vec4(clamp(visibility / float(SLICES), 0.0, 1.0));
}
