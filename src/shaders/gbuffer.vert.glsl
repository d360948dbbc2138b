#version 450 core
// G-buffer pass, vertex stage: object space attributes to view space.
layout(location = 0) in vec3 inPosition;   // object space
layout(location = 1) in vec3 inNormal;     // object space, unit
layout(location = 2) in vec3 inTangent;    // object space, unit or 0
layout(location = 3) in float inCurvature; // κ of SPEC §5 (object source)
#ifdef PRIMSHADE_ALBEDO
layout(location = 4) in vec4 inColor;      // linear vertex colour (1 where the mesh has none)
layout(location = 5) in vec2 inUv;         // the first UV set, Assimp's (v up in the image)
out vec4 vColor;
out vec2 vUv;
#endif

uniform mat4 uObjectToView;   // column-vector GL matrix (row-vector Mat4d storage)
uniform mat3 uNormalMatrix;   // inverse transpose of the linear part of uObjectToView
uniform mat4 uProjection;     // view to clip

out vec3 vPosition;  // view space
out vec3 vNormal;    // view space
out vec3 vTangent;   // view space
out float vCurvature;

void main() {
    vec4 p = uObjectToView * vec4(inPosition, 1.0);
    vPosition = p.xyz;
    vNormal = uNormalMatrix * inNormal;
    vTangent = mat3(uObjectToView) * inTangent;
    vCurvature = inCurvature;
#ifdef PRIMSHADE_ALBEDO
    vColor = inColor;
    vUv = inUv;
#endif
    gl_Position = uProjection * p;
}
