// SHA-256 content hashes (OpenSSL libcrypto) for up-to-date checks and provenance.
#pragma once

#include <string>
#include <string_view>

namespace exo::io {

/// The SHA-256 of `bytes` as 64 lowercase hex digits.
std::string sha256_hex(std::string_view bytes);

/// The SHA-256 of a file's content (streamed); throws InputError naming the file when it cannot be read.
std::string sha256_file(const std::string& path);

}  // namespace exo::io
