// Bit-for-bit comparison of doubles: what "identical" means wherever the project checks a reproduction (a replayed
// training log, a recomputed metrics.json, a restored observation).
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

namespace exo {

/// The same 64 bits (so 0.0 and -0.0 differ); any two NaNs count as the same (a NaN is written as null).
inline bool same_bits(double a, double b) {
  if (std::isnan(a) && std::isnan(b)) return true;
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

}  // namespace exo
