// Object-space AO bake, pass 2 (compute): for every bake point (a vertex or a light-map
// texel) and the current direction d, add its cosine weight max(0, n.d) to the total and,
// when no stored layer lies between the point and the feeler length R along d, to the
// visible sum. The list of all layers lets R be smaller than the mesh: the occluder that
// matters is the nearest one above the point, not the outermost one.
#version 450 core

layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Counts { uint counts[]; };
layout(std430, binding = 1) readonly buffer Heights { float heights[]; };
layout(std430, binding = 2) readonly buffer Points { vec4 points[]; };    // xyz (w unused)
layout(std430, binding = 3) readonly buffer Normals { vec4 normals[]; };  // unit xyz
layout(std430, binding = 4) buffer Sums { vec2 sums[]; };  // (visible weight, total weight)
layout(std430, binding = 5) buffer Overflow { uint overflow[]; };  // [0]: most layers met

uniform vec3 u_center;
uniform vec3 u_dir;
uniform vec3 u_right;
uniform vec3 u_up;
uniform float u_half;
uniform vec2 u_jitter;
uniform int u_size;
uniform int u_layers;
uniform int u_count;     // number of bake points
uniform float u_radius;  // feeler length R
uniform float u_offset;  // normal offset of the query point (about a texel)
uniform float u_bias;    // height bias: layers closer above the point are its own surface

void main()
{
    uint i = gl_GlobalInvocationID.x;
    if (i >= uint(u_count)) return;
    vec3 n = normals[i].xyz;
    float w = dot(n, u_dir);
    if (w <= 0.0) return;  // below the point's horizon: no weight, nothing to test
    vec3 rel = points[i].xyz + n * u_offset - u_center;
    vec2 ndc = vec2(dot(rel, u_right), dot(rel, u_up)) / u_half + u_jitter;
    ivec2 texel = clamp(ivec2(floor((ndc * 0.5 + 0.5) * float(u_size))), 0, u_size - 1);
    uint index = uint(texel.y * u_size + texel.x);
    uint stored = counts[index];
    if (stored > uint(u_layers)) atomicMax(overflow[0], stored);
    uint used = min(stored, uint(u_layers));
    float height = dot(rel, u_dir);
    // The normal offset (a texel) keeps the point's own plane below it anywhere in its
    // texel, so a constant bias is enough (a slope bias would hide real creases).
    float low = height + u_bias;
    // R is measured from the surface point itself, not from the lifted one
    float high = dot(points[i].xyz - u_center, u_dir) + u_radius;
    bool hit = false;
    for (uint k = 0u; k < used; ++k) {
        float h = heights[index * uint(u_layers) + k];
        hit = hit || (h > low && h <= high);
    }
    sums[i] += vec2(hit ? 0.0 : w, w);
}
