#include "io/encoding.h"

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

}  // namespace exo::io
