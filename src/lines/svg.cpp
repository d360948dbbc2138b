// Strokes as SVG (render --lines-svg): one filled <path> per stroke, its outline (the
// centre line offset by half the width on each side, round ends where the width is not 0),
// in image coordinates, so that a vector program gets the strokes as drawn.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "primshade/core/layer_schema.hpp"
#include "primshade/lines/lines.hpp"

namespace primshade::lines {

namespace {

std::string num(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3f", x);
    std::string s = buf;
    while (!s.empty() && s.back() == '0') {
        s.pop_back();
    }
    if (!s.empty() && s.back() == '.') {
        s.pop_back();
    }
    return s == "-0" ? "0" : s;
}

std::string hexColor(const Color& c) {
    char buf[8];
    const auto ch = [](double v) { return static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * 255)); };
    std::snprintf(buf, sizeof buf, "#%02x%02x%02x", ch(c.r), ch(c.g), ch(c.b));
    return buf;
}

const char* cssBlend(BlendMode mode) {
    switch (mode) {
        case BlendMode::Over: return "normal";
        case BlendMode::Add: return "plus-lighter";
        case BlendMode::Multiply: return "multiply";
        case BlendMode::Screen: return "screen";
        case BlendMode::Lighten: return "lighten";
        case BlendMode::Darken: return "darken";
    }
    return "normal";
}

// The unit normal (left of the direction of travel, y down) at point i.
void normalAt(const Stroke& s, std::size_t i, double& nx, double& ny) {
    const std::size_t n = s.points.size();
    const StrokePoint& p = s.points[i];
    const StrokePoint& prev = (i > 0) ? s.points[i - 1] : (s.closed ? s.points[n - 1] : p);
    const StrokePoint& next = (i + 1 < n) ? s.points[i + 1] : (s.closed ? s.points[0] : p);
    double dx = next.x - prev.x, dy = next.y - prev.y;
    const double l = std::hypot(dx, dy);
    if (l > 0) {
        dx /= l, dy /= l;
    } else {
        dx = 1, dy = 0;
    }
    nx = dy, ny = -dx;
}

std::string outline(const Stroke& s) {
    const std::size_t n = s.points.size();
    std::string left, right;
    std::vector<std::pair<double, double>> L(n), R(n);
    for (std::size_t i = 0; i < n; ++i) {
        double nx, ny;
        normalAt(s, i, nx, ny);
        const double h = s.points[i].width / 2;
        L[i] = {s.points[i].x + nx * h, s.points[i].y + ny * h};
        R[i] = {s.points[i].x - nx * h, s.points[i].y - ny * h};
    }
    std::string d;
    if (s.closed) {
        for (std::size_t i = 0; i < n; ++i) {
            d += (i == 0 ? "M" : " L") + num(L[i].first) + " " + num(L[i].second);
        }
        d += " Z";
        for (std::size_t i = n; i-- > 0;) {
            d += (i == n - 1 ? " M" : " L") + num(R[i].first) + " " + num(R[i].second);
        }
        return d + " Z";
    }
    for (std::size_t i = 0; i < n; ++i) {
        d += (i == 0 ? "M" : " L") + num(L[i].first) + " " + num(L[i].second);
    }
    const auto cap = [&](double w, const std::pair<double, double>& to) {
        if (w > 0) {
            d += " A" + num(w / 2) + " " + num(w / 2) + " 0 0 1 " + num(to.first) + " " + num(to.second);
        } else {
            d += " L" + num(to.first) + " " + num(to.second);
        }
    };
    cap(s.points[n - 1].width, R[n - 1]);
    for (std::size_t i = n - 1; i-- > 0;) {
        d += " L" + num(R[i].first) + " " + num(R[i].second);
    }
    cap(s.points[0].width, L[0]);
    return d + " Z";
}

}  // namespace

std::string strokesSvg(const std::vector<Stroke>& strokes, const Style& style, int width, int height) {
    std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    out += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(width) + "\" height=\"" +
           std::to_string(height) + "\" viewBox=\"0 0 " + std::to_string(width) + " " + std::to_string(height) +
           "\">\n";
    for (std::size_t s = 0; s < style.lines.size(); ++s) {
        const LineSet& set = style.lines[s];
        if (!set.enabled) {
            continue;
        }
        std::string group;
        for (const Stroke& stroke : strokes) {
            if (stroke.lineSet != s || stroke.points.size() < 2) {
                continue;
            }
            double opacity = 0;
            for (const StrokePoint& p : stroke.points) {
                opacity += p.opacity;
            }
            opacity /= static_cast<double>(stroke.points.size());
            group += "    <path d=\"" + outline(stroke) + "\"";
            if (opacity < 1) {
                group += " fill-opacity=\"" + num(opacity) + "\"";
            }
            group += "/>\n";
        }
        out += "  <g id=\"lines-" + std::to_string(s) + "\" fill=\"" + hexColor(set.color) + "\" fill-rule=\"nonzero\"";
        if (set.blend != BlendMode::Over) {
            out += " style=\"mix-blend-mode:" + std::string(cssBlend(set.blend)) + "\"";
        }
        out += ">\n" + group + "  </g>\n";
    }
    return out + "</svg>\n";
}

}  // namespace primshade::lines
