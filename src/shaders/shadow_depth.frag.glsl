#version 450 core
// Shadow-map depth pass, fragment stage: depth only (both faces cast, SPEC §3b).
void main() {}
