// The single Simbody include of src/sim, made C++20-safe.
//
// Simbody 3.7's index types (SimTK_DEFINE_UNIQUE_INDEX_TYPE: MobilizedBodyIndex, SubsystemIndex,
// ...) compare only with built-in integers; under C++20's rewritten comparison candidates `a == b`
// between two such indices is ambiguous (g++ 12 errors inside Simbody's own headers). This
// exact-match operator, declared before the headers and found by argument-dependent lookup,
// resolves that; it compares the integer values, as the library's operators do. No class layout
// changes (cf. the NDEBUG pitfall, toolchain.md §2.0).
#pragma once

namespace SimTK {
template <class T>
requires requires(const T& t) {
  t.isValidExtended();
  static_cast<int>(t);
}
constexpr bool operator==(const T& a, const T& b) {
  return static_cast<int>(a) == static_cast<int>(b);
}
}  // namespace SimTK

#include <Simbody.h>
