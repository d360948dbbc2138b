#version 450 core
// Coverage pass, fragment stage (with gbuffer.vert): 1 in every sample of a multisampled
// R8 target that a triangle of the mesh covers. No depth test: the mesh's silhouette over
// the background is what coverage A measures (SPEC §4, §7).
layout(location = 0) out float outCoverage;

void main() { outCoverage = 1.0; }
