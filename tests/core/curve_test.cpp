// Curve evaluation (SPEC §6), light angles (SPEC §3) and StyleError's message.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "primshade/core/error.hpp"
#include "primshade/core/param.hpp"
#include "primshade/core/style.hpp"

namespace primshade {
namespace {

Curve makeCurve(Interpolation interpolation) {
    Curve curve;
    curve.driver = Driver::Time;
    curve.keys = {{0, 10}, {1, 20}, {3, 0}};
    curve.interpolation = interpolation;
    return curve;
}

TEST(Curve, LinearInterpolatesBetweenNeighbours) {
    const Curve curve = makeCurve(Interpolation::Linear);
    EXPECT_DOUBLE_EQ(curve.evaluate(0), 10);
    EXPECT_DOUBLE_EQ(curve.evaluate(0.25), 12.5);
    EXPECT_DOUBLE_EQ(curve.evaluate(0.5), 15);
    EXPECT_DOUBLE_EQ(curve.evaluate(1), 20);
    EXPECT_DOUBLE_EQ(curve.evaluate(2), 10);
    EXPECT_DOUBLE_EQ(curve.evaluate(2.5), 5);
    EXPECT_DOUBLE_EQ(curve.evaluate(3), 0);
}

TEST(Curve, SmoothUsesSmoothstepBetweenNeighbours) {
    const Curve curve = makeCurve(Interpolation::Smooth);
    EXPECT_DOUBLE_EQ(curve.evaluate(0), 10);
    EXPECT_DOUBLE_EQ(curve.evaluate(0.5), 15);                         // smoothstep(0.5) = 0.5
    EXPECT_DOUBLE_EQ(curve.evaluate(0.25), 10 + 10 * (0.0625 * 2.5));  // t²(3 - 2t) = 0.15625
    EXPECT_DOUBLE_EQ(curve.evaluate(0.75), 10 + 10 * (0.5625 * 1.5));  // 0.84375
    EXPECT_DOUBLE_EQ(curve.evaluate(1), 20);
    EXPECT_DOUBLE_EQ(curve.evaluate(1.5), 20 - 20 * smoothWeight(0.25));
    EXPECT_DOUBLE_EQ(curve.evaluate(3), 0);
    // Flat tangents at the keys: close to a key the value barely moves.
    EXPECT_NEAR(curve.evaluate(1e-4), 10, 1e-6);
    EXPECT_NEAR(curve.evaluate(1 - 1e-4), 20, 1e-6);
}

TEST(Curve, ConstantTakesTheLastKeyAtOrBelow) {
    const Curve curve = makeCurve(Interpolation::Constant);
    EXPECT_DOUBLE_EQ(curve.evaluate(0), 10);
    EXPECT_DOUBLE_EQ(curve.evaluate(0.999), 10);
    EXPECT_DOUBLE_EQ(curve.evaluate(1), 20);
    EXPECT_DOUBLE_EQ(curve.evaluate(2.999), 20);
    EXPECT_DOUBLE_EQ(curve.evaluate(3), 0);
}

TEST(Curve, ConstantBeyondTheEnds) {
    for (const Interpolation interpolation : {Interpolation::Linear, Interpolation::Smooth, Interpolation::Constant}) {
        const Curve curve = makeCurve(interpolation);
        EXPECT_DOUBLE_EQ(curve.evaluate(-1), 10);
        EXPECT_DOUBLE_EQ(curve.evaluate(-1e300), 10);
        EXPECT_DOUBLE_EQ(curve.evaluate(-std::numeric_limits<double>::infinity()), 10);
        EXPECT_DOUBLE_EQ(curve.evaluate(3.5), 0);
        EXPECT_DOUBLE_EQ(curve.evaluate(1e300), 0);
        EXPECT_DOUBLE_EQ(curve.evaluate(std::numeric_limits<double>::infinity()), 0);
        // A NaN driver gives the first key rather than reading out of bounds.
        EXPECT_DOUBLE_EQ(curve.evaluate(std::numeric_limits<double>::quiet_NaN()), 10);
    }
}

TEST(Curve, SingleKeyIsConstant) {
    Curve curve;
    curve.keys = {{2, 7}};
    for (const Interpolation interpolation : {Interpolation::Linear, Interpolation::Smooth, Interpolation::Constant}) {
        curve.interpolation = interpolation;
        EXPECT_DOUBLE_EQ(curve.evaluate(-5), 7);
        EXPECT_DOUBLE_EQ(curve.evaluate(2), 7);
        EXPECT_DOUBLE_EQ(curve.evaluate(5), 7);
    }
}

TEST(Curve, ExactAtEveryKey) {
    Curve curve;
    curve.keys = {{-2, 0.1}, {0.3, 0.7}, {0.30000000000000004, 0.2}, {10, 1.0 / 3.0}};
    for (const Interpolation interpolation : {Interpolation::Linear, Interpolation::Smooth, Interpolation::Constant}) {
        curve.interpolation = interpolation;
        for (const CurveKey& key : curve.keys) {
            EXPECT_EQ(curve.evaluate(key.x), key.y);
        }
    }
}

TEST(Curve, LinearIsMonotoneBetweenKeys) {
    Curve curve;
    curve.keys = {{0, 0}, {1, 1}};
    double previous = -1;
    for (int i = 0; i <= 1000; ++i) {
        const double y = curve.evaluate(i / 1000.0);
        EXPECT_GE(y, previous);
        EXPECT_GE(y, 0);
        EXPECT_LE(y, 1);
        previous = y;
    }
}

TEST(Param, ConstantAndCurve) {
    const Param constant(42.5);
    EXPECT_TRUE(constant.isConstant());
    EXPECT_EQ(constant.curve(), nullptr);
    EXPECT_DOUBLE_EQ(constant.evaluate(123), 42.5);

    const Param curve(makeCurve(Interpolation::Linear));
    EXPECT_FALSE(curve.isConstant());
    ASSERT_NE(curve.curve(), nullptr);
    EXPECT_DOUBLE_EQ(curve.evaluate(0.5), 15);
    EXPECT_NE(constant, curve);
    EXPECT_EQ(curve, Param(makeCurve(Interpolation::Linear)));
}

TEST(SmoothWeight, KnownValues) {
    EXPECT_DOUBLE_EQ(smoothWeight(0), 0);
    EXPECT_DOUBLE_EQ(smoothWeight(0.5), 0.5);
    EXPECT_DOUBLE_EQ(smoothWeight(1), 1);
}

void expectVec(const Vec3d& actual, double x, double y, double z) {
    EXPECT_NEAR(actual[0], x, 1e-15);
    EXPECT_NEAR(actual[1], y, 1e-15);
    EXPECT_NEAR(actual[2], z, 1e-15);
}

TEST(DirectionFromAngles, KnownValues) {
    // Azimuth turns about +Y from +Z toward +X; elevation rises toward +Y.
    EXPECT_EQ(directionFromAngles(0, 0), (Vec3d{0, 0, 1}));
    EXPECT_EQ(directionFromAngles(90, 0), (Vec3d{1, 0, 0}));
    EXPECT_EQ(directionFromAngles(180, 0), (Vec3d{0, 0, -1}));
    EXPECT_EQ(directionFromAngles(-90, 0), (Vec3d{-1, 0, 0}));
    EXPECT_EQ(directionFromAngles(270, 0), (Vec3d{-1, 0, 0}));
    EXPECT_EQ(directionFromAngles(450, 0), (Vec3d{1, 0, 0}));
    EXPECT_EQ(directionFromAngles(37, 90), (Vec3d{0, 1, 0}));
    EXPECT_EQ(directionFromAngles(0, -90), (Vec3d{0, -1, 0}));
    const double h = std::sqrt(0.5);
    expectVec(directionFromAngles(45, 0), h, 0, h);
    expectVec(directionFromAngles(0, 45), 0, h, h);
    expectVec(directionFromAngles(90, 45), h, h, 0);
    expectVec(directionFromAngles(-135, 0), -h, 0, -h);
    expectVec(directionFromAngles(30, 60), 0.5 * 0.5, std::sqrt(3.0) / 2, std::sqrt(3.0) / 2 * 0.5);
}

TEST(DirectionFromAngles, UnitLength) {
    for (double az = -720; az <= 720; az += 17.3) {
        for (double el = -90; el <= 90; el += 7.9) {
            const Vec3d d = directionFromAngles(az, el);
            EXPECT_NEAR(d[0] * d[0] + d[1] * d[1] + d[2] * d[2], 1, 1e-14);
        }
    }
}

TEST(StyleError, JoinsErrors) {
    const StyleError error("a.json", {"layers[0].cutoff: 200 is outside [0.01, 180]", "$: missing required key \"x\""});
    EXPECT_STREQ(error.what(), "a.json: layers[0].cutoff: 200 is outside [0.01, 180]; $: missing required key \"x\"");
    EXPECT_EQ(error.file(), "a.json");
    EXPECT_EQ(error.errors().size(), 2u);
    const Error& base = error;  // one exception type for user errors
    EXPECT_NE(std::string(base.what()).find("a.json"), std::string::npos);
}

}  // namespace
}  // namespace primshade
