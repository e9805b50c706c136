#version 330 core
// A simple "gloss" texture (lecture slide 7): Phong lighting whose specular coefficient
// is read from a texture on the surface. Where the gloss map is 0 there is no highlight.
uniform sampler2D GlossMap;
uniform vec3 LightPos;
uniform vec3 CameraPosition;
uniform vec3 BaseColor;         // @ui color default=#3a6ea5
uniform float Shininess;        // @ui min=1 max=200 step=1 default=30
uniform float SpecularStrength; // @ui min=0 max=2 step=0.05 default=1

in vec3 position_world;
in vec3 normal_world;
in vec2 uv;

out vec4 fragColor;

void main()
{
    vec3 n = normalize(normal_world);
    vec3 l = normalize(LightPos - position_world);
    vec3 v = normalize(CameraPosition - position_world);
    float gloss = texture(GlossMap, uv).r;      // the per-surface specular coefficient
#ifdef SHOW_GLOSS
    fragColor = vec4(vec3(gloss), 1.0);
#else
    float diffuse = max(dot(n, l), 0.0);
    float specular = diffuse > 0.0 ? pow(max(dot(reflect(-l, n), v), 0.0), Shininess) : 0.0;
    vec3 color = BaseColor * (0.12 + 0.88 * diffuse) + SpecularStrength * gloss * specular;
    fragColor = vec4(color, 1.0);
#endif
}
