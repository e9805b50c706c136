#version 330 core
// The scene around the mirror sphere: the room (one big box seen from inside) and a ring
// of coloured blocks (instances of one cube, placed by gl_InstanceID). The same shader
// draws the scene into the cube map (through shaderworks/cubemap/layered_cube.geom, which
// reads the CubeVertex block) and onto the screen (straight to scene.frag).
uniform mat4 ModelToWorldMatrix;
uniform mat3 ModelNormalMatrix;
uniform mat4 ViewProjectionMatrix;
uniform int RingCount;          // @ui min=0 max=16 step=1 default=0 label="Blocks on the ring (0: none)"
uniform float RingRadius;       // @ui min=0 max=5 step=0.05 default=2.2
uniform vec4 BaseColor;         // @ui color default=#ffffffff

layout(location = 0) in vec3 vPosition;
layout(location = 1) in vec3 vNormal;
layout(location = 2) in vec2 vTexCoord;

out CubeVertex {
    vec3 world;
    vec3 normal;
    vec2 uv;
    vec4 color;
} vout;

vec3 hue(float h)
{
    return clamp(abs(mod(h * 6.0 + vec3(0.0, 4.0, 2.0), 6.0) - 3.0) - 1.0, 0.0, 1.0);
}

void main()
{
    vec3 p = (ModelToWorldMatrix * vec4(vPosition, 1.0)).xyz;
    vec3 n = ModelNormalMatrix * vNormal;
    vec4 colour = BaseColor;
    if (RingCount > 0) {
        // block i: on a circle about +y, turned to face the centre, alternately high and low
        float angle = 6.2831853 * (float(gl_InstanceID) + 0.5) / float(RingCount);
        float c = cos(angle);
        float s = sin(angle);
        mat3 turn = mat3(c, 0.0, -s, 0.0, 1.0, 0.0, s, 0.0, c);
        float lift = (gl_InstanceID % 2 == 0) ? 0.35 : -0.25;
        p = turn * p + vec3(RingRadius * s, lift, RingRadius * c);
        n = turn * n;
        colour = vec4(mix(hue(float(gl_InstanceID) / float(RingCount)), vec3(1.0), 0.15), 1.0);
    }
    vout.world = p;
    vout.normal = n;
    vout.uv = vTexCoord;
    vout.color = colour;
    gl_Position = ViewProjectionMatrix * vec4(p, 1.0);
}
