#version 330 core
// Shells and fins fur (lecture slides 82-87), vertex stage of the skin and the shells.
// Instance i of the mesh is the offset surface at relative height
// h = (i + FirstShell) / ShellCount along the hair (slides 82-83: "render several shells
// around the original geometry ... easily done in the vertex shader"): instances = 16 with
// FirstShell = 1 draws the 16 shells h = 1/16 .. 1, instances = 1 with FirstShell = 0 the
// skin. ShellCount must equal the shells pass's `instances`.
#include <shaderworks/fur/fur_length.glsl>
#include <shaderworks/fur/fur_comb.glsl>
#include <shaderworks/fur/fur_offset.glsl>

uniform mat4 ModelToWorldMatrix;
uniform mat4 WorldToModelMatrix;
uniform mat3 ModelNormalMatrix;
uniform mat4 ViewProjectionMatrix;

uniform int ShellCount;         // @ui min=1 max=64 step=1 default=16 label="Shells (= instances)"
uniform int FirstShell;         // @ui min=0 max=1 step=1 default=1 label="First shell (0 = skin)"
uniform float FurLength;        // @ui min=0 max=0.4 step=0.005 default=0.12
uniform float LengthVariation;  // @ui min=0 max=1 step=0.01 default=0.55
uniform float LengthFrequency;  // @ui min=0.5 max=16 step=0.1 default=4.0
uniform vec3 Gravity;           // @ui min=-1 max=1 step=0.01 default=0,-1,0 label="Pull (world)"
uniform float Bend;             // @ui min=0 max=2 step=0.01 default=0.55
uniform float Swirl;            // @ui min=0 max=3.1416 step=0.01 default=1.1
uniform float SwirlFrequency;   // @ui min=0.5 max=16 step=0.1 default=2.5

layout(location = 0) in vec3 vPosition;
layout(location = 1) in vec3 vNormal;
layout(location = 2) in vec2 vTexCoord;

out vec3 fWorld;     // world position on the shell
out vec3 fNormal;    // skin normal (world)
out vec3 fTangent;   // hair direction at this height (world, unnormalised)
out vec3 fModel;     // the hair's root, model space (colour pattern)
out vec2 fUV;
out float fHeight;   // relative height h in [0, 1]

void main()
{
    float h = float(gl_InstanceID + FirstShell) / float(ShellCount);
    vec3 n = normalize(vNormal);
    float len = fur_length(vPosition, FurLength, LengthVariation, LengthFrequency, 1u);
    vec3 pull = mat3(WorldToModelMatrix) * Gravity;
    vec3 comb = fur_comb(vPosition, n, pull, Swirl, SwirlFrequency, 2u);
    vec3 p = fur_offset(vPosition, n, comb, len, Bend, h);

    vec4 world = ModelToWorldMatrix * vec4(p, 1.0);
    fWorld = world.xyz;
    fNormal = ModelNormalMatrix * n;
    // d/dh of fur_offset: the strand's direction at this height
    fTangent = mat3(ModelToWorldMatrix) * (n + 2.0 * Bend * h * comb);
    fModel = vPosition;
    fUV = vTexCoord;
    fHeight = h;
    gl_Position = ViewProjectionMatrix * world;
}
