// Counts in messages (text.hpp).
#include <gtest/gtest.h>

#include "primshade/core/text.hpp"

namespace primshade {
namespace {

TEST(Text, PluralIsSingularForExactlyOne) {
    EXPECT_EQ(plural(1, "triangle", "triangles"), "1 triangle");
    EXPECT_EQ(plural(0, "triangle", "triangles"), "0 triangles");
    EXPECT_EQ(plural(2, "frame", "frames"), "2 frames");
    EXPECT_EQ(plural(1, "vertex", "vertices"), "1 vertex");
    EXPECT_EQ(plural(35000, "vertex", "vertices"), "35000 vertices");
}

}  // namespace
}  // namespace primshade
