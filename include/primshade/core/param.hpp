// Param: a numeric style parameter that is a number or a curve over a driver (SPEC §6).
//
// Values are kept in the file's unit (degrees for angles) and in double precision so that
// a style round-trips losslessly; the frame setup converts them to the float uniforms
// that the shaders consume.
#pragma once

#include <variant>
#include <vector>

namespace primshade {

// What a curve is keyed on (SPEC §6).
enum class Driver {
    Time,         // seconds (--time)
    Depth,        // clamp((-P.z - near) / (far - near), 0, 1), per pixel
    Facing,       // n.v, per pixel
    LightFacing,  // l.v with v = (0,0,1), per layer
    Distance,     // camera to scene centre, scene units (renders only)
};

// Interpolation between neighbouring keys (curves) or stops (ramps).
enum class Interpolation {
    Linear,
    Smooth,    // smoothstep between neighbours
    Constant,  // the last key (stop) at or below x
};

// True for drivers whose value changes from pixel to pixel.
constexpr bool isPerPixel(Driver d) { return d == Driver::Depth || d == Driver::Facing; }

struct CurveKey {
    double x = 0;  // driver value, strictly increasing along a curve
    double y = 0;  // parameter value, file unit
    bool operator==(const CurveKey&) const = default;
};

struct Curve {
    Driver driver = Driver::Time;
    std::vector<CurveKey> keys;  // at least one
    Interpolation interpolation = Interpolation::Linear;

    // y at driver value x: constant beyond the first and last key.
    double evaluate(double x) const;
    bool operator==(const Curve&) const = default;
};

// Smoothstep weight in [0, 1] for t in [0, 1] (t^2 (3 - 2t)).
constexpr double smoothWeight(double t) { return t * t * (3.0 - 2.0 * t); }

class Param {
public:
    Param(double value = 0) : value_(value) {}        // NOLINT(google-explicit-constructor)
    Param(Curve curve) : value_(std::move(curve)) {}  // NOLINT(google-explicit-constructor)

    bool isConstant() const { return std::holds_alternative<double>(value_); }
    // Precondition: isConstant().
    double constant() const { return std::get<double>(value_); }
    // nullptr when constant.
    const Curve* curve() const { return std::get_if<Curve>(&value_); }

    // The value for a driver value x (ignored when constant).
    double evaluate(double x) const { return isConstant() ? constant() : curve()->evaluate(x); }

    bool operator==(const Param&) const = default;

private:
    std::variant<double, Curve> value_;
};

}  // namespace primshade
