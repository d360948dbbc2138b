#include "python/src/arrays.hpp"

#include <algorithm>
#include <memory>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace primshade::python {

namespace {

template <typename Owner>
py::capsule ownerCapsule(std::unique_ptr<Owner> owner) {
    return py::capsule(owner.release(), [](void* p) { delete static_cast<Owner*>(p); });
}

py::ssize_t side(int n) { return static_cast<py::ssize_t>(n); }

}  // namespace

std::string shapeText(const py::array& array) {
    std::string s = "(";
    for (py::ssize_t i = 0; i < array.ndim(); ++i) {
        s += (i > 0 ? ", " : "") + std::to_string(array.shape(i));
    }
    return s + (array.ndim() == 1 ? ",)" : ")");
}

py::array_t<float> toArray(image::ImageF&& image) {
    auto owner = std::make_unique<image::ImageF>(std::move(image));
    const image::ImageF& im = *owner;
    float* data = owner->data.data();
    const py::ssize_t f = sizeof(float);
    const py::ssize_t c = im.channels;
    if (im.channels == 1) {
        return {{side(im.height), side(im.width)}, {side(im.width) * f, f}, data, ownerCapsule(std::move(owner))};
    }
    return {
        {side(im.height), side(im.width), c}, {side(im.width) * c * f, c * f, f}, data, ownerCapsule(std::move(owner))};
}

py::array_t<float> toArray(std::vector<float>&& plane, int width, int height) {
    auto owner = std::make_unique<std::vector<float>>(std::move(plane));
    float* data = owner->data();
    const py::ssize_t f = sizeof(float);
    return {{side(height), side(width)}, {side(width) * f, f}, data, ownerCapsule(std::move(owner))};
}

py::array_t<float> interleave(const std::vector<float>& x, const std::vector<float>& y, const std::vector<float>& z,
                              int width, int height) {
    py::array_t<float> out({side(height), side(width), py::ssize_t{3}});
    float* o = out.mutable_data();
    const std::size_t n = x.size();
    for (std::size_t i = 0; i < n; ++i) {
        o[3 * i] = x[i];
        o[3 * i + 1] = y[i];
        o[3 * i + 2] = z[i];
    }
    return out;
}

void splitPlanes(const FloatArray& array, int width, int height, const char* what, std::vector<float>& x,
                 std::vector<float>& y, std::vector<float>& z) {
    if (array.ndim() != 3 || array.shape(0) != height || array.shape(1) != width || array.shape(2) != 3) {
        throw py::value_error(std::string(what) + ": expected shape (" + std::to_string(height) + ", " +
                              std::to_string(width) + ", 3), got " + shapeText(array));
    }
    const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    x.resize(n);
    y.resize(n);
    z.resize(n);
    const float* in = array.data();
    float* px = x.data();
    float* py = y.data();
    float* pz = z.data();
    // The caller holds `array`; other Python threads may run meanwhile.
    const py::gil_scoped_release release;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1 << 16), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i < r.end(); ++i) {
            px[i] = in[3 * i];
            py[i] = in[3 * i + 1];
            pz[i] = in[3 * i + 2];
        }
    });
}

void copyPlane(const FloatArray& array, int width, int height, const char* what, std::vector<float>& plane) {
    const bool ok = (array.ndim() == 2 || (array.ndim() == 3 && array.shape(2) == 1)) && array.shape(0) == height &&
                    array.shape(1) == width;
    if (!ok) {
        throw py::value_error(std::string(what) + ": expected shape (" + std::to_string(height) + ", " +
                              std::to_string(width) + "), got " + shapeText(array));
    }
    const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    plane.resize(n);
    const float* in = array.data();
    float* out = plane.data();
    const py::gil_scoped_release release;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1 << 16), [&](const tbb::blocked_range<std::size_t>& r) {
        std::copy(in + r.begin(), in + r.end(), out + r.begin());
    });
}

}  // namespace primshade::python
