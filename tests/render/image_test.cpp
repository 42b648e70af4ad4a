#include "render/image.h"

#include <gtest/gtest.h>

namespace exo::render {
namespace {

TEST(ActivationColour, EndpointsAreBlueAndRedAndClamped) {
  const Rgb off = activation_colour(0), on = activation_colour(1);
  EXPECT_GT(off.b, off.r + 0.5f);
  EXPECT_GT(on.r, on.b + 0.7f);
  EXPECT_EQ(activation_colour(-3), off);
  EXPECT_EQ(activation_colour(7), on);
  /* Linear blend: the midpoint is the mean of the endpoints. */
  const Rgb mid = activation_colour(0.5);
  EXPECT_NEAR(mid.r, (off.r + on.r) / 2, 1e-6);
  EXPECT_NEAR(mid.b, (off.b + on.b) / 2, 1e-6);
  /* Redness grows monotonically with activation. */
  float last = -2;
  for (int i = 0; i <= 10; ++i) {
    const Rgb c = activation_colour(i / 10.0);
    EXPECT_GT(c.r - c.b, last);
    last = c.r - c.b;
  }
}

TEST(Image, FillBlitAndClipping) {
  Image img = make_image(6, 4, {1, 1, 1});
  fill_rect(img, 4, 2, 10, 10, {0, 0, 0});  // clipped to x 4..5, y 2..3
  EXPECT_EQ(img.at(5, 3)[0], 0);
  EXPECT_EQ(img.at(3, 3)[0], 255);
  EXPECT_EQ(img.at(5, 1)[0], 255);
  const Image red = make_image(2, 2, {1, 0, 0});
  blit(img, red, -1, -1);  // only (0, 0) lands inside
  EXPECT_EQ(img.at(0, 0)[1], 0);
  EXPECT_EQ(img.at(1, 0)[1], 255);
  EXPECT_EQ(img.at(0, 1)[1], 255);
  EXPECT_EQ(img.at(0, 0)[3], 255);
}

TEST(Image, DownsampleAveragesBlocks) {
  Image img = make_image(4, 2, {0, 0, 0});
  fill_rect(img, 0, 0, 1, 1, {1, 1, 1});  // one white pixel of the left 2x2 block
  fill_rect(img, 2, 0, 2, 2, {1, 0, 0});  // right block all red
  const Image d = downsample(img, 2);
  ASSERT_EQ(d.width, 2);
  ASSERT_EQ(d.height, 1);
  EXPECT_EQ(d.at(0, 0)[0], 64);  // (255 + 2) / 4 rounded
  EXPECT_EQ(d.at(1, 0)[0], 255);
  EXPECT_EQ(d.at(1, 0)[1], 0);
}

TEST(Text, GlyphPixelsAndWidth) {
  EXPECT_EQ(text_width("", 2), 0);
  EXPECT_EQ(text_width("AB", 1), 11);
  EXPECT_EQ(text_width("AB", 3), 33);
  Image img = make_image(20, 10, {1, 1, 1});
  draw_text(img, 1, 1, "I", 1, {0, 0, 0});
  /* 'I' is ".###." / "..#.." x5 / ".###.": top bar at x 2..4, stem at x 3. */
  EXPECT_EQ(img.at(1, 1)[0], 255);
  EXPECT_EQ(img.at(2, 1)[0], 0);
  EXPECT_EQ(img.at(4, 1)[0], 0);
  EXPECT_EQ(img.at(3, 4)[0], 0);
  EXPECT_EQ(img.at(2, 4)[0], 255);
  EXPECT_EQ(img.at(2, 7)[0], 0);
  /* Lower case draws as upper case; unknown characters as '?'. */
  Image a = make_image(20, 10, {1, 1, 1}), b = a, q = a, u = a;
  draw_text(a, 0, 0, "h", 1, {0, 0, 0});
  draw_text(b, 0, 0, "H", 1, {0, 0, 0});
  draw_text(q, 0, 0, "?", 1, {0, 0, 0});
  draw_text(u, 0, 0, "~", 1, {0, 0, 0});
  EXPECT_EQ(a, b);
  EXPECT_EQ(q, u);
  EXPECT_NE(a, q);
}

}  // namespace
}  // namespace exo::render
