#version 450 core
// View-depth pass, fragment stage (with gbuffer.vert; renderer.cpp, renderViewDepth): the
// view depth -P.z of the nearest surface at each pixel centre, the value the G-buffer pass's
// P gives there (the same vertex stage, depth test and interpolation), into one R32F target
// cleared to +infinity. A fragment whose normal does not normalise (a zero or non-finite
// vertex normal: the G-buffer pass's pixel is background for its readers) writes +infinity
// and still occludes, as in the G-buffer pass. SPEC §6b line visibility reads it.
in vec3 vPosition;
in vec3 vNormal;

layout(location = 0) out float outDepth;

void main() {
    vec3 n = normalize(vNormal);
    outDepth = dot(n, n) > 0.25 ? -vPosition.z : uintBitsToFloat(0x7f800000u);
}
