#version 330 core
// Displacement mapping (slide 80): "fragment shader ray-casts against height field; shade
// or discard pixel depending on ray test". The ray from the eye enters the prism here; it
// is marched to where it leaves the prism, and the first crossing of the surface
// z = sine_height(x, y) (model space) is shaded and written to gl_FragDepth. A ray that
// misses the surface inside this prism is discarded: the next prism along it carries on.
#include <shaderworks/displacement/sine_height.glsl>
#include <shaderworks/displacement/sine_height_gradient.glsl>
#include <shaderworks/displacement/prism_exit.glsl>
uniform float Height;           // @ui min=0 max=0.5 step=0.005 default=0.25
#define HEIGHT_FIELD(p) sine_height(p, Height)
#include <shaderworks/displacement/height_raycast.glsl>
#include <shaderworks/lighting/lighting_model.glsl>

uniform mat4 ModelToWorldMatrix;
uniform mat4 WorldToModelMatrix;
uniform mat3 ModelNormalMatrix;
uniform mat4 ViewProjectionMatrix;
uniform vec3 CameraPosition;
uniform vec3 LightPos;
uniform int Steps;              // @ui min=4 max=256 step=1 default=48 label="March steps per prism"
uniform vec3 LowColor;          // @ui color default=#2f5d8a
uniform vec3 HighColor;         // @ui color default=#e8c27a
uniform float GridLines;        // @ui min=0 max=32 step=1 default=8 label="Grid lines per unit"

in vec3 PrismPoint;
flat in vec3 PrismA;
flat in vec3 PrismB;
flat in vec3 PrismC;

out vec4 FragColor;

void main()
{
    vec3 eye = (WorldToModelMatrix * vec4(CameraPosition, 1.0)).xyz;
    vec3 d = normalize(PrismPoint - eye);
    vec3 n = normalize(cross(PrismB - PrismA, PrismC - PrismA));
    float t_max = prism_exit(PrismPoint, d, PrismA, PrismB, PrismC, n, Height);
    float t;
    if (!height_raycast(PrismPoint, d, t_max, Steps, t)) {
        discard;
    }
    vec3 hit = PrismPoint + t * d;
    vec4 clip = ViewProjectionMatrix * (ModelToWorldMatrix * vec4(hit, 1.0));
    gl_FragDepth = 0.5 * clip.z / clip.w + 0.5;

    vec2 g = sine_height_gradient(hit.xy, Height);
    vec3 normal = normalize(ModelNormalMatrix * vec3(-g, 1.0));
    vec3 world = (ModelToWorldMatrix * vec4(hit, 1.0)).xyz;
    vec3 l = normalize(LightPos - world);
    vec3 v = normalize(CameraPosition - world);
    vec3 base = mix(LowColor, HighColor, clamp(hit.z / max(Height, 1e-6), 0.0, 1.0));
    // grid lines on the (x, y) parameter plane make the displacement easy to read (fixed
    // width: derivatives are undefined after the ray cast's discard)
    vec2 cell = abs(fract(hit.xy * GridLines + 0.5) - 0.5);
    float line = 1.0 - smoothstep(0.03, 0.06, min(cell.x, cell.y));
    base *= 1.0 - 0.35 * line;
    FragColor = vec4(base * lightingModel(normal, l, v, 40.0).rgb, 1.0);
}
