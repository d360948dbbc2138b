// numpy <-> primshade buffers for the Python module.
//
// Outputs are zero-copy: a C++ buffer (ImageF, a plane) is moved to the heap and the numpy
// array views it, owning it through a capsule. Inputs are converted once: numpy's
// forcecast gives C-contiguous float32 (a copy only when the array is not already that),
// and interleaved H x W x 3 vectors are split into the G-buffer's planes.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "primshade/image/image.hpp"

namespace primshade::python {

namespace py = pybind11;

using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

// Zero-copy views: the array owns the moved buffer.
py::array_t<float> toArray(image::ImageF&& image);                              // H x W x C (C > 1) or H x W (C = 1)
py::array_t<float> toArray(std::vector<float>&& plane, int width, int height);  // H x W

// H x W x 3 interleaved from three planes (a copy).
py::array_t<float> interleave(const std::vector<float>& x, const std::vector<float>& y, const std::vector<float>& z,
                              int width, int height);

// Splits an H x W x 3 array into three planes (resized to H * W). Throws ValueError naming
// `what` when the shape is not (height, width, 3).
void splitPlanes(const FloatArray& array, int width, int height, const char* what, std::vector<float>& x,
                 std::vector<float>& y, std::vector<float>& z);
// Copies an H x W (or H x W x 1) array into `plane`. Throws ValueError as above.
void copyPlane(const FloatArray& array, int width, int height, const char* what, std::vector<float>& plane);

// "(480, 640, 3)" for messages.
std::string shapeText(const py::array& array);

}  // namespace primshade::python
