#version 330 core
// Variable-length output (slide 70: "1 primitive in, k primitives out"): every point
// becomes EmitCount triangles, petals around it; EmitCount = 0 destroys the point.
//
// max_vertices must bound what one invocation emits (slide 76). Vertices emitted past
// it are undefined behaviour in GL; Mesa drops them silently, so a shader that trusts its
// uniform would lose petals without a word. This one clamps EmitCount to MAX_PETALS.
#define MAX_PETALS 8
layout(points) in;
layout(triangle_strip, max_vertices = 24) out;   // 3 * MAX_PETALS

uniform int EmitCount;   // @ui min=0 max=8 step=1 default=5 label="triangles per point"
uniform float Size;      // @ui min=0 max=0.2 step=0.005 default=0.04 label="petal length (clip units)"
uniform vec2 Resolution; // fed by shaderworks: keeps the petals round on a wide image

out vec4 gColor;

const float PI = 3.14159265;

vec3 hue(float h)
{
    return clamp(abs(mod(h * 6.0 + vec3(0.0, 4.0, 2.0), 6.0) - 3.0) - 1.0, 0.0, 1.0);
}

void main()
{
    int count = clamp(EmitCount, 0, MAX_PETALS);
    vec4 centre = gl_in[0].gl_Position;
    float half_angle = 0.8 * PI / float(max(count, 1));
    vec2 aspect = vec2(Resolution.y / Resolution.x, 1.0);
    for (int i = 0; i < count; ++i) {
        float angle = 0.5 * PI + 2.0 * PI * float(i) / float(count);
        vec4 colour = vec4(hue(float(i) / float(count)), 1.0);
        vec2 left = vec2(cos(angle - half_angle), sin(angle - half_angle));
        vec2 right = vec2(cos(angle + half_angle), sin(angle + half_angle));
        gl_Position = centre;
        gColor = vec4(1.0);
        EmitVertex();
        gl_Position = centre + vec4(2.0 * Size * left * aspect, 0.0, 0.0);
        gColor = colour;
        EmitVertex();
        gl_Position = centre + vec4(2.0 * Size * right * aspect, 0.0, 0.0);
        gColor = colour;
        EmitVertex();
        EndPrimitive();
    }
}
