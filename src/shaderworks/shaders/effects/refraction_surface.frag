#version 330 core
// description: one surface layer for the refraction search (slides 61 and 64): the
//   camera-space normal (xyz) and view depth -z (w, > 0) of the faces the pass keeps, into an
//   rgba32f target cleared to 0 (w = 0: nothing there). With cull = "front" these are the
//   back faces, the exit surface's depth and normal maps in one texture; the k-bounce
//   variant draws the front faces too (cull = "back").
in vec3 viewPosition;
in vec3 viewNormal;
layout(location = 0) out vec4 Surface;
void main()
{
    Surface = vec4(normalize(viewNormal), -viewPosition.z);
}
