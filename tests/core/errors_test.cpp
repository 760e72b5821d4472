// errors_test.cpp: the two kinds of failure.
//
// Expected properties: an InputError's message is FILE:LINE:COLUMN: FIELD: WHAT, with the
// line and column left out when unknown and the field when empty, and each part can be
// read back; HAPTO_ASSERT does nothing when its condition holds and, when it does not,
// prints where and what and aborts (a death test: the process really dies).
#include <gtest/gtest.h>

#include "hapto/core/errors.hpp"

namespace hapto {
namespace {

TEST(InputError, TheMessageNamesFileLineColumnAndField) {
  const InputError e("scene.yaml", 12, 5, "objects[0].mass_kg", "-1 is outside [0, 100] kg");
  EXPECT_STREQ(e.what(), "scene.yaml:12:5: objects[0].mass_kg: -1 is outside [0, 100] kg");
  EXPECT_EQ(e.file(), "scene.yaml");
  EXPECT_EQ(e.line(), 12);
  EXPECT_EQ(e.column(), 5);
  EXPECT_EQ(e.field(), "objects[0].mass_kg");
  EXPECT_STREQ(InputError("mesh.stl", 0, 0, "", "cut short").what(), "mesh.stl: cut short");
  EXPECT_STREQ(InputError("--device", 0, 0, "device", "unknown").what(),
               "--device: device: unknown");
}

int checked_half(int n) {
  HAPTO_ASSERT(n % 2 == 0, "an even count");
  return n / 2;
}

TEST(InvariantDeathTest, ABrokenInvariantSaysWhereAndAborts) {
  EXPECT_EQ(checked_half(4), 2);
  EXPECT_DEATH(checked_half(3),
               "invariant broken at .*errors_test.cpp:[0-9]+: n % 2 == 0 \\(an even count\\)");
}

}  // namespace
}  // namespace hapto
