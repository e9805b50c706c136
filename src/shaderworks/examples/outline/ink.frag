#version 330 core
// Fullscreen pass: edges where neighbouring normals or depths differ, drawn in ink.
uniform sampler2D Albedo;
uniform sampler2D Normals;
uniform sampler2D Depth;
uniform vec2 Resolution;        // fed by shaderworks: the target size in pixels
uniform vec3 InkColor;
uniform vec3 Paper;
uniform float EdgeThreshold;    // how different neighbours must be to count as an edge

in vec2 uv;
out vec4 fragColor;

float edge_strength(vec2 p)
{
    vec2 px = 1.0 / Resolution;
    vec3 n = texture(Normals, p).xyz;
    float d = texture(Depth, p).r;
    float strength = 0.0;
    for (int i = 0; i < 4; ++i) {
        vec2 offset = vec2(i == 0 ? 1.0 : (i == 1 ? -1.0 : 0.0), i == 2 ? 1.0 : (i == 3 ? -1.0 : 0.0));
        vec3 n2 = texture(Normals, p + offset * px).xyz;
        float d2 = texture(Depth, p + offset * px).r;
        strength = max(strength, length(n - n2));
        strength = max(strength, abs(d - d2) * 200.0);
    }
    return strength;
}

void main()
{
    vec4 albedo = texture(Albedo, uv);
    vec3 base = mix(Paper, albedo.rgb, albedo.a);
    float ink = smoothstep(EdgeThreshold, EdgeThreshold * 1.5, edge_strength(uv));
    fragColor = vec4(mix(base, InkColor, ink), 1.0);
}
