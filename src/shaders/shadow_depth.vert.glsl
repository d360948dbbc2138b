#version 450 core
// Shadow-map depth pass (src/gl/shadow_pass.cpp), vertex stage: object-space positions into
// one casting light's map (orthographic along the light, fit to the scene's bounding sphere).
layout(location = 0) in vec3 inPosition;  // object space

uniform mat4 uObjectToMapClip;  // column-vector GL matrix

void main() { gl_Position = uObjectToMapClip * vec4(inPosition, 1.0); }
