// description: the G-buffer fragment shader of the SSAO passes (issue 12): camera-space
//   position (w = 1 where covered, the cleared 0 elsewhere) and unit camera-space normal
//   (interpolated, not flipped towards the viewer, like the reference's `normal`).
// use: a pass's fragment = "<shaderworks/effects/gbuffer_view.frag>" into a target with
//   colors = { position = "rgba32f", normal = "rgba32f" } and depth = true
#version 330 core
in vec3 viewPosition;
in vec3 viewNormal;

layout(location = 0) out vec4 position;
layout(location = 1) out vec4 normal;

void main() {
    position = vec4(viewPosition, 1.0);
    normal = vec4(normalize(viewNormal), 0.0);
}
