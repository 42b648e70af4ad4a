// Text encodings for embedding binary data (figures inlined into the self-contained HTML report).
#pragma once

#include <string>
#include <string_view>

namespace exo::io {

/// Standard base64 (RFC 4648, with padding) of `bytes`, via OpenSSL's EVP_EncodeBlock.
std::string base64_encode(std::string_view bytes);

}  // namespace exo::io
