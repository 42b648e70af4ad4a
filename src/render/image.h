// RGBA8 images (row 0 = top row), colours, the activation colour map, and CPU compositing helpers
// used to lay out filmstrips: fill, blit, box-filter downsampling, and a built-in 5x7 bitmap font
// for labels.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

namespace exo::render {

/// A colour with components in [0, 1] (linear in the 8-bit value, no gamma handling).
struct Rgb {
  float r = 0, g = 0, b = 0;
  bool operator==(const Rgb&) const = default;
};

/// An 8-bit RGBA image, rows top to bottom, 4 bytes per pixel (R, G, B, A).
struct Image {
  int width = 0;                   ///< [px]
  int height = 0;                  ///< [px]
  std::vector<std::uint8_t> rgba;  ///< width * height * 4 bytes, row-major, row 0 at the top.

  /// The 4 bytes of pixel (x, y) (x to the right, y down, 0-based). Requires 0 <= x < width, 0 <= y
  /// < height.
  const std::uint8_t* at(int x, int y) const;
  std::uint8_t* at(int x, int y);
  bool operator==(const Image&) const = default;
};

/// A width x height image filled with one opaque colour.
Image make_image(int width, int height, const Rgb& colour);

/// Converts a colour to bytes (components clamped to [0, 1], rounded).
std::uint8_t to_byte(float c);

/// The muscle colour for an activation a (clamped to [0, 1]): linear RGB blend from blue (0.20,
/// 0.30, 0.85) at a = 0 to red (0.90, 0.10, 0.10) at a = 1, the convention of the OpenSim GUI and
/// SCONE studio (inactive muscles blue, active red).
Rgb activation_colour(double a);

/// Copies `src` into `dst` with its top-left corner at (x, y); parts outside `dst` are clipped.
void blit(Image& dst, const Image& src, int x, int y);

/// Fills the rectangle [x, x + w) x [y, y + h) of `img` (clipped) with an opaque colour.
void fill_rect(Image& img, int x, int y, int w, int h, const Rgb& colour);

/// Averages factor x factor pixel blocks (box filter); requires both sizes divisible by factor
/// >= 1.
Image downsample(const Image& src, int factor);

/// Width in pixels of `text` in the built-in 5x7 font at integer `scale` (6 * scale per character,
/// minus the trailing 1 * scale gap).
int text_width(std::string_view text, int scale);

/// Draws `text` with the built-in 5x7 bitmap font (upper-case letters, digits, space and
/// ()-.,:/%+_=?'; lower case is drawn as upper case, other characters as '?'), top-left corner at
/// (x, y), each font pixel a scale x scale square; clipped to the image.
void draw_text(Image& img, int x, int y, std::string_view text, int scale, const Rgb& colour);

}  // namespace exo::render
