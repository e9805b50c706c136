#version 330 core
// Writes two colour attachments (MRT): location 0 = albedo (lit), 1 = normal.
uniform vec3 LightPos;
uniform vec3 BaseColor;

in vec3 position_world;
in vec3 normal_world;

layout(location = 0) out vec4 albedo;
layout(location = 1) out vec4 normal_out;

void main()
{
    vec3 n = normalize(normal_world);
    float diffuse = max(dot(n, normalize(LightPos - position_world)), 0.0);
    // three tone bands: a cel-shading look that the ink pass outlines
    float band = diffuse > 0.66 ? 1.0 : (diffuse > 0.25 ? 0.7 : 0.45);
    albedo = vec4(BaseColor * band, 1.0);
    normal_out = vec4(n, 1.0);
}
