// PNG encoding and decoding in memory with libpng (8-bit RGBA). Files are written by the caller
// through io::write_file_atomic, so render never leaves a half-written PNG behind.
#pragma once

#include <string>
#include <string_view>

#include "render/image.h"

namespace exo::render {

/// Encoding options.
struct PngOptions {
  int compression_level =
      2;  ///< zlib level 0..9; 1-3 is ~2x faster than the default 6 for ~1.4x the bytes
          ///< (toolchain.md §3: 14 ms at level 1 vs 23 ms at 6 for 800x600).
};

/// The PNG bytes of an RGBA image (colour type RGB_ALPHA, 8 bits, no time or text chunks, so equal
/// images give equal bytes). Requires a non-empty image and 0 <= compression_level <= 9.
std::string encode_png(const Image& image, const PngOptions& options = {});

/// Width and height [px] from a PNG's header (IHDR), read with libpng.
struct PngSize {
  int width = 0;
  int height = 0;
};

/// Reads the header of PNG bytes; throws InputError("<name>", ...) when they are not a PNG.
PngSize read_png_size(std::string_view bytes, std::string_view name = "png");

/// Decodes PNG bytes of any colour type to 8-bit RGBA; throws InputError("<name>", ...) when they
/// are not a valid PNG.
Image decode_png(std::string_view bytes, std::string_view name = "png");

}  // namespace exo::render
