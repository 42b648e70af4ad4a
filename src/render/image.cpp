#include "render/image.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "core/error.h"

namespace exo::render {
namespace {

/* A glyph of the 5x7 font: 7 rows of 5 cells, '#' = ink, row 0 at the top. */
struct Glyph {
  char c;
  const char* rows;
};

/* clang-format off */
constexpr Glyph kFont[] = {
    {'A', ".###.#...##...#######...##...##...#"}, {'B', "####.#...##...#####.#...##...#####."},
    {'C', ".###.#...##....#....#....#...#.###."}, {'D', "####.#...##...##...##...##...#####."},
    {'E', "######....#....####.#....#....#####"}, {'F', "######....#....####.#....#....#...."},
    {'G', ".###.#...##....#.####...##...#.####"}, {'H', "#...##...##...#######...##...##...#"},
    {'I', ".###...#....#....#....#....#...###."}, {'J', "..###...#....#....#....#.#..#..##.."},
    {'K', "#...##..#.#.#..##...#.#..#..#.#...#"}, {'L', "#....#....#....#....#....#....#####"},
    {'M', "#...###.###.#.##.#.##...##...##...#"}, {'N', "#...##...###..##.#.##..###...##...#"},
    {'O', ".###.#...##...##...##...##...#.###."}, {'P', "####.#...##...#####.#....#....#...."},
    {'Q', ".###.#...##...##...##.#.##..#..##.#"}, {'R', "####.#...##...#####.#.#..#..#.#...#"},
    {'S', ".#####....#.....###.....#....#####."}, {'T', "#####..#....#....#....#....#....#.."},
    {'U', "#...##...##...##...##...##...#.###."}, {'V', "#...##...##...##...##...#.#.#...#.."},
    {'W', "#...##...##...##.#.##.#.##.#.#.#.#."}, {'X', "#...##...#.#.#...#...#.#.#...##...#"},
    {'Y', "#...##...#.#.#...#....#....#....#.."}, {'Z', "#####....#...#...#...#...#....#####"},
    {'0', ".###.#...##..###.#.###..##...#.###."}, {'1', "..#...##....#....#....#....#...###."},
    {'2', ".###.#...#....#...#...#...#...#####"}, {'3', "#####...#...#.....#.....##...#.###."},
    {'4', "...#...##..#.#.#..#.#####...#....#."}, {'5', "######....####.....#....##...#.###."},
    {'6', "..##..#...#....####.#...##...#.###."}, {'7', "#####....#...#...#...#....#....#..."},
    {'8', ".###.#...##...#.###.#...##...#.###."}, {'9', ".###.#...##...#.####....#...#..##.."},
    {'(', "...#...#...#....#....#.....#.....#."}, {')', ".#.....#.....#....#....#...#...#..."},
    {'-', "...............#####..............."}, {'.', "..........................##...##.."},
    {',', ".....................##....#...#..."}, {':', "......##...##........##...##......."},
    {'/', ".........#...#...#...#...#........."}, {'%', "##...##..#...#...#...#...#..##...##"},
    {'+', ".......#....#..#####..#....#......."}, {'_', "..............................#####"},
    {'=', "..........#####.....#####.........."}, {'?', ".###.#...#....#...#...#.........#.."},
    {'\'', "..#....#...#......................."}, {' ', "..................................."},
};
/* clang-format on */

const char* find_glyph(char c) {
  if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  for (const Glyph& g : kFont) {
    if (g.c == c) return g.rows;
  }
  return find_glyph('?');
}

}  // namespace

const std::uint8_t* Image::at(int x, int y) const {
  EXO_DEMAND(x >= 0 && x < width && y >= 0 && y < height, "pixel inside the image");
  return rgba.data() + 4 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                            static_cast<std::size_t>(x));
}

std::uint8_t* Image::at(int x, int y) {
  return const_cast<std::uint8_t*>(static_cast<const Image&>(*this).at(x, y));
}

std::uint8_t to_byte(float c) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(c, 0.0f, 1.0f) * 255.0f));
}

Image make_image(int width, int height, const Rgb& colour) {
  EXO_DEMAND(width >= 0 && height >= 0, "image size");
  Image img;
  img.width = width;
  img.height = height;
  img.rgba.resize(4 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  fill_rect(img, 0, 0, width, height, colour);
  return img;
}

Rgb activation_colour(double a) {
  const float t = static_cast<float>(std::clamp(std::isfinite(a) ? a : 0.0, 0.0, 1.0));
  constexpr Rgb kInactive{0.20f, 0.30f, 0.85f}, kActive{0.90f, 0.10f, 0.10f};
  return {kInactive.r + t * (kActive.r - kInactive.r), kInactive.g + t * (kActive.g - kInactive.g),
          kInactive.b + t * (kActive.b - kInactive.b)};
}

void blit(Image& dst, const Image& src, int x, int y) {
  const int x0 = std::max(0, x), x1 = std::min(dst.width, x + src.width);
  if (x0 >= x1) return;
  for (int row = std::max(0, y); row < std::min(dst.height, y + src.height); ++row) {
    std::copy_n(src.at(x0 - x, row - y), 4 * (x1 - x0), dst.at(x0, row));
  }
}

void fill_rect(Image& img, int x, int y, int w, int h, const Rgb& colour) {
  const std::uint8_t px[4] = {to_byte(colour.r), to_byte(colour.g), to_byte(colour.b), 255};
  for (int row = std::max(0, y); row < std::min(img.height, y + h); ++row) {
    for (int col = std::max(0, x); col < std::min(img.width, x + w); ++col) {
      std::copy_n(px, 4, img.at(col, row));
    }
  }
}

Image downsample(const Image& src, int factor) {
  EXO_DEMAND(factor >= 1 && src.width % factor == 0 && src.height % factor == 0,
             "downsample factor divides the size");
  if (factor == 1) return src;
  Image out;
  out.width = src.width / factor;
  out.height = src.height / factor;
  out.rgba.resize(4 * static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height));
  const int n = factor * factor;
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      int sum[4] = {0, 0, 0, 0};
      for (int dy = 0; dy < factor; ++dy) {
        const std::uint8_t* p = src.at(x * factor, y * factor + dy);
        for (int dx = 0; dx < factor; ++dx, p += 4) {
          for (int c = 0; c < 4; ++c) sum[c] += p[c];
        }
      }
      std::uint8_t* q = out.at(x, y);
      for (int c = 0; c < 4; ++c) q[c] = static_cast<std::uint8_t>((sum[c] + n / 2) / n);
    }
  }
  return out;
}

int text_width(std::string_view text, int scale) {
  if (text.empty()) return 0;
  return (6 * static_cast<int>(text.size()) - 1) * scale;
}

void draw_text(Image& img, int x, int y, std::string_view text, int scale, const Rgb& colour) {
  EXO_DEMAND(scale >= 1, "text scale >= 1");
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char* rows = find_glyph(text[i]);
    const int gx = x + 6 * scale * static_cast<int>(i);
    for (int r = 0; r < 7; ++r) {
      for (int c = 0; c < 5; ++c) {
        if (rows[5 * r + c] == '#')
          fill_rect(img, gx + c * scale, y + r * scale, scale, scale, colour);
      }
    }
  }
}

}  // namespace exo::render
