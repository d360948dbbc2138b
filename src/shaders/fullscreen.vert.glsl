#version 450 core
// One triangle, the lower-left half of a viewport twice the image's size (renderer.cpp):
// it covers the image with no edge inside it. The fragment shaders address texels with
// gl_FragCoord (GL rows: y = 0 is the bottom of the image).
void main() {
    vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));  // (0,0) (2,0) (0,2)
    gl_Position = vec4(p - 1.0, 0.0, 1.0);
}
