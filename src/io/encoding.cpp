#include "io/encoding.h"

#include <algorithm>

#include <openssl/evp.h>

#include "core/error.h"

namespace exo::io {

std::string base64_encode(std::string_view bytes) {
  std::string out(4 * ((bytes.size() + 2) / 3) + 1, '\0');
  const int n = EVP_EncodeBlock(reinterpret_cast<unsigned char*>(out.data()),
                                reinterpret_cast<const unsigned char*>(bytes.data()), static_cast<int>(bytes.size()));
  EXO_DEMAND(n >= 0);
  out.resize(static_cast<std::size_t>(n));
  return out;
}

std::size_t first_invalid_utf8(std::string_view text) {
  const auto* p = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  const auto cont = [&](std::size_t i) { return i < n && (p[i] & 0xC0) == 0x80; };
  for (std::size_t i = 0; i < n;) {
    const unsigned char c = p[i];
    if (c < 0x80) {
      ++i;
    } else if (c >= 0xC2 && c <= 0xDF) {
      if (!cont(i + 1)) return i;
      i += 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      /* E0: no overlong (second byte >= A0); ED: no surrogates (second byte < A0) */
      if (!cont(i + 1) || !cont(i + 2) || (c == 0xE0 && p[i + 1] < 0xA0) || (c == 0xED && p[i + 1] >= 0xA0)) return i;
      i += 3;
    } else if (c >= 0xF0 && c <= 0xF4) {
      /* F0: no overlong (second byte >= 90); F4: nothing above U+10FFFF (second byte < 90) */
      if (!cont(i + 1) || !cont(i + 2) || !cont(i + 3) || (c == 0xF0 && p[i + 1] < 0x90) ||
          (c == 0xF4 && p[i + 1] >= 0x90))
        return i;
      i += 4;
    } else {
      return i;  // a continuation byte without a lead, C0/C1 (overlong) or F5..FF
    }
  }
  return std::string_view::npos;
}

SourceMark mark_at_offset(std::string_view text, std::size_t offset, const std::string& name) {
  offset = std::min(offset, text.size());
  int line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < offset; ++i)
    if (text[i] == '\n') ++line, line_start = i + 1;
  return SourceMark{name, line, static_cast<int>(offset - line_start) + 1};
}

}  // namespace exo::io
