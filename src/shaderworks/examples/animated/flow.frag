#version 330 core
// Animated noise (lecture slide 30): v = noise2(f*x + t, f*y + t) — the time uniform
// shifts the noise, so the pattern drifts; f sets the spatial frequency. Written with the
// GLSL built-in noise2 (shaderworks supplies a working one).
uniform float Time;             // seconds, fed by shaderworks
uniform vec2 Resolution;
uniform float f;                // @ui min=1 max=20 step=0.5 default=3  label="frequency f"
uniform float Speed;            // @ui min=0 max=4 step=0.1 default=1

in vec2 uv;
out vec4 fragColor;

void main()
{
    float t = Speed * Time;
    vec2 p = uv * vec2(Resolution.x / Resolution.y, 1.0);
    vec2 v = noise2(vec2(f * p.x + t, f * p.y + t));      // the slide's call
    vec2 w = noise2(vec2(2.0 * f * p.x - t, 2.0 * f * p.y + 0.5 * t));
    float glow = 0.5 + 0.35 * v.x + 0.15 * w.y;
    vec3 color = mix(vec3(0.05, 0.1, 0.3), vec3(1.0, 0.55, 0.2), glow);
    color += 0.5 * vec3(1.0, 0.9, 0.6) * pow(max(v.y, 0.0), 3.0);
    fragColor = vec4(color, 1.0);
}
