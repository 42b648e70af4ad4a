// Shared test helper: the message of the InputError a call throws, "" when it throws none.
#pragma once

#include <string>

#include "core/error.h"

namespace exo::testing {

template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace exo::testing
