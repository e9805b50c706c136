// Object-space AO bake, pass 1 (fragment): append the height of every surface layer that
// covers this texel to a per-texel list (an A-buffer of fixed depth u_layers). No depth
// test: front and back faces, all layers, each stored once, in no particular order.
#version 450 core

layout(std430, binding = 0) buffer Counts { uint counts[]; };    // layers seen per texel
layout(std430, binding = 1) buffer Heights { float heights[]; };  // u_layers per texel

uniform int u_size;    // side of the map in texels
uniform int u_layers;  // slots per texel

in float vHeight;

void main()
{
    ivec2 texel = ivec2(gl_FragCoord.xy);
    uint index = uint(texel.y * u_size + texel.x);
    uint slot = atomicAdd(counts[index], 1u);
    if (slot < uint(u_layers)) {
        heights[index * uint(u_layers) + slot] = vHeight;
    }
}
