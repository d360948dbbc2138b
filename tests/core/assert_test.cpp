// PRIMSHADE_EXPECTS (core/assert.hpp): a broken precondition aborts with one line naming
// it where checks are compiled (no NDEBUG: Debug and the asan preset), and costs nothing,
// not even evaluating its condition, where they are not (Release).
#include <gtest/gtest.h>

#include "primshade/core/assert.hpp"
#include "primshade/core/param.hpp"

namespace primshade {
namespace {

#ifdef NDEBUG

TEST(Expects, ReleaseBuildsDoNotEvaluateTheCondition) {
    int evaluated = 0;
    PRIMSHADE_EXPECTS(++evaluated > 100, "never evaluated in a Release build");
    EXPECT_EQ(evaluated, 0);
}

#else

TEST(Expects, AHeldPreconditionIsEvaluatedOnceAndPasses) {
    int evaluated = 0;
    PRIMSHADE_EXPECTS(++evaluated == 1, "evaluated once");
    EXPECT_EQ(evaluated, 1);
}

TEST(ExpectsDeathTest, ABrokenPreconditionAbortsNamingIt) {
    EXPECT_DEATH(PRIMSHADE_EXPECTS(1 + 1 == 3, "arithmetic holds"),
                 "primshade: precondition failed: arithmetic holds \\(1 \\+ 1 == 3\\) at .*assert_test.cpp");
}

TEST(ExpectsDeathTest, ACurveWithoutKeysIsAProgrammerError) {
    const Curve empty;
    EXPECT_DEATH(static_cast<void>(empty.evaluate(0.5)), "a curve has at least one key");
}

#endif

}  // namespace
}  // namespace primshade
