#version 120
// Clouds from the GLSL built-in noise, as a legacy fragment-only shader: five octaves of
// noise1 (lecture slide 30: "v = noise(f*x + t)"), persistence 1/2. Mesa's own noise1
// returns 0; shaderworks injects a real implementation.
uniform vec2 u_resolution;
uniform float u_time;

void main()
{
    vec2 p = gl_FragCoord.xy / u_resolution.y * 3.0;
    float sum = 0.0;
    float amplitude = 0.5;
    for (int octave = 0; octave < 5; ++octave) {
        sum += amplitude * noise1(vec3(p, 0.1 * u_time));
        p *= 2.0;
        amplitude *= 0.5;
    }
    float cloud = smoothstep(-0.2, 0.6, sum);
    vec3 sky = mix(vec3(0.25, 0.45, 0.85), vec3(0.6, 0.75, 0.95), gl_FragCoord.y / u_resolution.y);
    gl_FragColor = vec4(mix(sky, vec3(1.0), cloud), 1.0);
}
