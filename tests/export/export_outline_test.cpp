// The outline's helpers (export_outline.h).
#include "pattern/io/export_outline.h"

#include <gtest/gtest.h>

namespace pattern {
namespace {

PatternOutline box(double width, double height) {
  PatternOutline o;
  o.lo = Vec2(0, 0);
  o.hi = Vec2(width, height);
  o.name_at = Vec2(width / 2, height / 2);
  return o;
}

// 8 mm on a piece that has room, less on one that has not (24 by 14 mm, the tights' flap
// right_back_2 in the tenth session; 29 by 16 mm since its second solve), never below 2 mm;
// counted in characters, not UTF-8 bytes.
TEST(export_outline, a_name_is_8_mm_high_where_it_fits_and_shrinks_to_fit_a_small_piece) {
  EXPECT_EQ(name_height(box(300, 200), "right_back_1"), 8.0);
  EXPECT_NEAR(name_height(box(24, 14), "right_back_2"), 24 / (0.6 * 12), 1e-12);
  EXPECT_NEAR(name_height(box(300, 5), "sleeve"), 5.0, 1e-12) << "a low piece limits the height";
  EXPECT_EQ(name_height(box(3, 3), "right_back_2"), 2.0);
  EXPECT_EQ(name_height(box(24, 14), "\xc3\xa9\xc3\xa9"), name_height(box(24, 14), "ee"));
  PatternOutline lopsided = box(100, 50);
  lopsided.name_at = Vec2(10, 25);  // 10 mm from the left edge: 20 mm of room across
  EXPECT_NEAR(name_height(lopsided, "abcdefgh"), 20 / (0.6 * 8), 1e-12);
}

}  // namespace
}  // namespace pattern
