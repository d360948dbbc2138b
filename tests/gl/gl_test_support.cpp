#include "gl_test_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <numbers>
#include <utility>

#include "primshade/image/image.hpp"

namespace primshade::test {

gl::Context& glContext() {
    // Test-program state: one context for every test (contexts are costly to create).
    static std::unique_ptr<gl::Context> context = gl::Context::createHeadless();
    context->makeCurrent();
    return *context;
}

geometry::Mesh uvSphere(double radius, Vec3d center, int segments, int rings) {
    geometry::Mesh m;
    const double pi = std::numbers::pi;
    for (int r = 0; r <= rings; ++r) {
        const double theta = pi * r / rings;  // from +Y down
        for (int s = 0; s <= segments; ++s) {
            const double phi = 2 * pi * s / segments;
            const double nx = std::sin(theta) * std::sin(phi), ny = std::cos(theta),
                         nz = std::sin(theta) * std::cos(phi);
            m.positions.push_back(static_cast<float>(center[0] + radius * nx));
            m.positions.push_back(static_cast<float>(center[1] + radius * ny));
            m.positions.push_back(static_cast<float>(center[2] + radius * nz));
            m.normals.push_back(static_cast<float>(nx));
            m.normals.push_back(static_cast<float>(ny));
            m.normals.push_back(static_cast<float>(nz));
            m.tangents.push_back(static_cast<float>(std::cos(phi)));
            m.tangents.push_back(0.0f);
            m.tangents.push_back(static_cast<float>(-std::sin(phi)));
            m.curvature.push_back(1.0f);
        }
    }
    const auto idx = [segments](int r, int s) { return static_cast<std::uint32_t>(r * (segments + 1) + s); };
    for (int r = 0; r < rings; ++r) {
        for (int s = 0; s < segments; ++s) {
            // Seen from outside, (r, s) -> (r+1, s) -> (r+1, s+1) is counter-clockwise.
            const std::uint32_t a = idx(r, s), b = idx(r + 1, s), c = idx(r + 1, s + 1), d = idx(r, s + 1);
            if (r != 0) {
                m.indices.insert(m.indices.end(), {a, b, d});
            }
            if (r != rings - 1) {
                m.indices.insert(m.indices.end(), {d, b, c});
            }
        }
    }
    return m;
}

ImageDiff compareImages(const image::ImageF& a, const image::ImageF& b, double over) {
    ImageDiff d;
    const std::size_t pixels = static_cast<std::size_t>(a.width) * static_cast<std::size_t>(a.height);
    const std::size_t ch = static_cast<std::size_t>(a.channels);
    std::size_t off = 0;
    double sum = 0;
    for (std::size_t i = 0; i < pixels; ++i) {
        bool bad = false;
        for (std::size_t c = 0; c < ch; ++c) {
            const double e = std::abs(static_cast<double>(a.data[i * ch + c]) - b.data[i * ch + c]);
            const double ee = std::isnan(e) ? 1e9 : e;
            sum += ee;
            d.maxAbs = std::max(d.maxAbs, ee);
            bad = bad || ee > over;
        }
        off += bad ? 1 : 0;
    }
    d.meanAbs = sum / static_cast<double>(pixels * ch);
    d.fractionOver = static_cast<double>(off) / static_cast<double>(pixels);
    return d;
}

void writeDiffImages(const std::string& name, const image::ImageF& actual, const image::ImageF& expected) {
    const auto rgb = [](const image::ImageF& img) {
        image::ImageF out(img.width, img.height, 3);
        for (std::size_t i = 0; i < out.data.size() / 3; ++i) {
            for (std::size_t c = 0; c < 3; ++c) {
                out.data[3 * i + c] = img.data[i * static_cast<std::size_t>(img.channels) + c];
            }
        }
        return out;
    };
    image::ImageF diff(actual.width, actual.height, 3);
    for (std::size_t i = 0; i < diff.data.size() / 3; ++i) {
        for (std::size_t c = 0; c < 3; ++c) {
            const std::size_t k = i * static_cast<std::size_t>(actual.channels) + c;
            diff.data[3 * i + c] = 16.0f * std::abs(actual.data[k] - expected.data[k]);
        }
    }
    image::writePng(name + "_actual.png", rgb(actual));
    image::writePng(name + "_expected.png", rgb(expected));
    image::writePng(name + "_diff.png", diff);
}

ScopedEnv::ScopedEnv(std::string name, const char* value) : name_(std::move(name)) {
    if (value != nullptr) {
        setenv(name_.c_str(), value, 1);
    } else {
        unsetenv(name_.c_str());
    }
}

ScopedEnv::~ScopedEnv() { unsetenv(name_.c_str()); }

}  // namespace primshade::test
