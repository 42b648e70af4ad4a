#include "render/png.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace exo::render {
namespace {

Image pattern(int w, int h) {
  Image img = make_image(w, h, {0, 0, 0});
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = img.at(x, y);
      p[0] = static_cast<std::uint8_t>(x * 7);
      p[1] = static_cast<std::uint8_t>(y * 13);
      p[2] = static_cast<std::uint8_t>((x * y) % 251);
      p[3] = static_cast<std::uint8_t>(255 - x);
    }
  }
  return img;
}

TEST(Png, RoundTripIsExactAtEveryLevel) {
  const Image img = pattern(37, 21);
  for (int level : {0, 1, 3, 9}) {
    const std::string bytes = encode_png(img, {level});
    ASSERT_GT(bytes.size(), 8u);
    EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    EXPECT_EQ(decode_png(bytes), img) << "level " << level;
    const PngSize size = read_png_size(bytes);
    EXPECT_EQ(size.width, 37);
    EXPECT_EQ(size.height, 21);
  }
}

TEST(Png, EqualImagesGiveEqualBytes) {
  EXPECT_EQ(encode_png(pattern(16, 9)), encode_png(pattern(16, 9)));
  EXPECT_NE(encode_png(pattern(16, 9)), encode_png(pattern(16, 10)));
}

TEST(Png, HigherLevelIsNotLarger) {
  const Image img = make_image(200, 100, {0.5f, 0.5f, 0.5f});
  EXPECT_LE(encode_png(img, {9}).size(), encode_png(img, {1}).size());
  EXPECT_LT(encode_png(img, {1}).size(), encode_png(img, {0}).size());
}

TEST(Png, GarbageIsAnInputError) {
  EXPECT_THROW(read_png_size("not a png at all", "x.png"), InputError);
  EXPECT_THROW(decode_png(std::string("\x89PNG\r\n\x1a\n", 8) + "truncated", "x.png"), InputError);
  try {
    read_png_size("GIF89a", "figure.png");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("figure.png"), std::string::npos);
  }
}

}  // namespace
}  // namespace exo::render
