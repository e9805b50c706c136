// description: what Shadertoy declares above an image shader (WebGL2, GLSL ES 3.00).
// shaderworks adds these lines after the shader's #version line (#version 300 es when it
// has none): the precision statements for ES shaders, and each uniform the shader does not
// declare itself. One declaration a line: the lines are picked by the uniform's name.
// Samplers are highp: ES gives sampler2D lowp by default, and Mesa then reads textures in
// 16-bit floats; desktop GPUs, where most Shadertoy shaders are written, read full floats.
// iGlobalTime is iTime's name before 2017: older shaders (and hosts such as Kodi's) use it.
precision highp float;
precision highp int;
precision highp sampler2D;
precision highp samplerCube;
precision highp sampler3D;
precision highp sampler2DArray;
uniform vec3 iResolution;
uniform float iTime;
uniform float iGlobalTime;
uniform float iTimeDelta;
uniform int iFrame;
uniform float iFrameRate;
uniform vec4 iMouse;
uniform vec4 iDate;
uniform float iSampleRate;
uniform vec3 iChannelResolution[4];
uniform float iChannelTime[4];
uniform sampler2D iChannel0;
uniform sampler2D iChannel1;
uniform sampler2D iChannel2;
uniform sampler2D iChannel3;
