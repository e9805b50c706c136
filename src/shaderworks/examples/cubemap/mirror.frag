#version 330 core
// Environment mapping: the reflected view ray looks the colour up in the cube map that the
// first passes rendered around the sphere's centre in one layered pass (slide 71). The
// cube target arrives as a samplerCube (its six layers copied into a cube texture).
uniform samplerCube Environment;
uniform vec3 CameraPosition;
uniform vec3 Tint;              // @ui color default=#f2f4ff
uniform float Reflectance;      // @ui min=0 max=1 step=0.01 default=0.85 label="Reflectance facing the eye"

in vec3 fWorld;
in vec3 fNormal;

out vec4 FragColor;

void main()
{
    vec3 n = normalize(fNormal);
    vec3 v = normalize(CameraPosition - fWorld);
    vec3 r = reflect(-v, n);
    vec3 colour = texture(Environment, r).rgb * Tint;
    float grazing = pow(1.0 - max(dot(n, v), 0.0), 5.0);  // Schlick: all reflects at grazing
    FragColor = vec4(colour * mix(Reflectance, 1.0, grazing), 1.0);
}
