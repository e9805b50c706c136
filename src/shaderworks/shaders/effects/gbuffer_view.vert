// description: the G-buffer vertex shader of the SSAO passes (issue 12): camera-space position
//   and normal of every vertex, for gbuffer_view.frag to write to rgba32f targets.
// use: a pass's vertex = "<shaderworks/effects/gbuffer_view.vert>"
#version 330 core
layout(location = 0) in vec3 vPosition;
layout(location = 1) in vec3 vNormal;

uniform mat4 ModelToWorldMatrix;
uniform mat4 CameraMatrix;
uniform mat4 ProjectionMatrix;

out vec3 viewPosition;
out vec3 viewNormal;

void main() {
    mat4 modelView = CameraMatrix * ModelToWorldMatrix;
    vec4 p = modelView * vec4(vPosition, 1.0);
    viewPosition = p.xyz;
    // the inverse transpose: right for non-uniform model scales too
    viewNormal = transpose(inverse(mat3(modelView))) * vNormal;
    gl_Position = ProjectionMatrix * p;
}
