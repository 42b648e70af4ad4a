#include "render/png.h"

#include <png.h>

#include <csetjmp>
#include <cstring>

#include "core/error.h"

namespace exo::render {
namespace {

void append_bytes(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), length);
}

void no_flush(png_structp) {}

/* Runs the libpng write sequence; only trivially destructible locals live across setjmp. */
bool write_png(const Image& image, int level, std::string* out) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, out, append_bytes, no_flush);
  png_set_compression_level(png, level);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
               static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGB_ALPHA,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y) {
    png_write_row(png, const_cast<png_bytep>(image.at(0, y)));
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

/* Reads the header into `img` (simplified libpng API); throws InputError when the bytes are not a
 * PNG. */
void begin_read(png_image& img, std::string_view bytes, std::string_view name) {
  std::memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&img, bytes.data(), bytes.size())) {
    std::string what = std::string("not a PNG (") + img.message + ")";
    png_image_free(&img);
    throw InputError(name, what);
  }
}

}  // namespace

std::string encode_png(const Image& image, const PngOptions& options) {
  EXO_DEMAND(image.width > 0 && image.height > 0, "non-empty image");
  EXO_DEMAND(image.rgba.size() == 4u * static_cast<std::size_t>(image.width) * image.height,
             "RGBA size");
  EXO_DEMAND(options.compression_level >= 0 && options.compression_level <= 9, "zlib level 0..9");
  std::string out;
  out.reserve(image.rgba.size() / 4);
  const bool ok = write_png(image, options.compression_level, &out);
  EXO_DEMAND(ok, "libpng failed to encode an image held in memory");
  return out;
}

PngSize read_png_size(std::string_view bytes, std::string_view name) {
  png_image img;
  begin_read(img, bytes, name);
  PngSize size{static_cast<int>(img.width), static_cast<int>(img.height)};
  png_image_free(&img);
  return size;
}

Image decode_png(std::string_view bytes, std::string_view name) {
  png_image img;
  begin_read(img, bytes, name);
  img.format = PNG_FORMAT_RGBA;
  Image out;
  out.width = static_cast<int>(img.width);
  out.height = static_cast<int>(img.height);
  out.rgba.resize(PNG_IMAGE_SIZE(img));
  if (!png_image_finish_read(&img, nullptr, out.rgba.data(), 0, nullptr)) {
    std::string what = std::string("corrupt PNG (") + img.message + ")";
    png_image_free(&img);
    throw InputError(name, what);
  }
  return out;
}

}  // namespace exo::render
