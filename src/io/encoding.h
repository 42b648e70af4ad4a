// Text encodings: base64 for embedding binary data (figures inlined into the self-contained HTML report), the
// UTF-8 check every config text passes (so that no stray byte reaches a report), and the line:col of a byte.
#pragma once

#include <string>
#include <string_view>

#include "core/error.h"

namespace exo::io {

/// Standard base64 (RFC 4648, with padding) of `bytes`, via OpenSSL's EVP_EncodeBlock.
std::string base64_encode(std::string_view bytes);

/// The offset of the first byte of `text` that does not begin a well-formed UTF-8 sequence (RFC 3629: no overlong
/// forms, no surrogates, nothing above U+10FFFF, no truncated sequence), or std::string_view::npos when all is.
std::size_t first_invalid_utf8(std::string_view text);

/// The position of byte `offset` of `text` (clamped to its end) in file `name`: 1-based line and 1-based column,
/// counted in bytes.
SourceMark mark_at_offset(std::string_view text, std::size_t offset, const std::string& name);

}  // namespace exo::io
