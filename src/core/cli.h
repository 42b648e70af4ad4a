// Small command-line helpers of the stand-alone tools (tools/: exo-sim, exo-walk, exo-render-pose,
// exo-figures) and of the stage and pipeline command lines: numbers and "name=value,..." lists with InputError messages naming the option,
// and the exit-2-on-InputError wrapper.
#pragma once

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"

namespace exo::cli {

/// A finite number; throws InputError(key, "expected a number, got ...").
inline double parse_number(const std::string& key, const std::string& text) {
  double v = 0;
  const char* e = text.data() + text.size();
  auto r = std::from_chars(text.data(), e, v);
  if (text.empty() || r.ec != std::errc() || r.ptr != e || !std::isfinite(v))
    throw InputError(key, "expected a number, got \"" + text + "\"");
  return v;
}

/// An integer; throws InputError(key, "expected an integer, got ...").
inline int parse_int(const std::string& key, const std::string& text) {
  int v = 0;
  const char* e = text.data() + text.size();
  auto r = std::from_chars(text.data(), e, v);
  if (text.empty() || r.ec != std::errc() || r.ptr != e)
    throw InputError(key, "expected an integer, got \"" + text + "\"");
  return v;
}

/// A whole count in [min, max] written in decimal digits (an iteration count on a command line); throws
/// InputError("command line", "<flag>: expected an iteration count <min>..<max>, got ...").
inline long long parse_count(const std::string& flag, const std::string& text, long long min, long long max) {
  long long v = 0;
  const char* e = text.data() + text.size();
  auto r = std::from_chars(text.data(), e, v);
  if (text.empty() || r.ec != std::errc() || r.ptr != e || v < min || v > max)
    throw InputError("command line", flag + ": expected an iteration count " + std::to_string(min) + ".." +
                                         std::to_string(max) + ", got \"" + text.substr(0, 20) + "\"");
  return v;
}

/// "a=1,b=2" as (name, value) pairs in order; a bare number item ("0.05", starting with a digit or
/// '.') means ("all", value). Anything else without a name is an InputError naming `key`.
inline std::vector<std::pair<std::string, double>> parse_assignments(const std::string& key,
                                                                     const std::string& text) {
  std::vector<std::pair<std::string, double>> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find(',', start);
    if (end == std::string::npos) end = text.size();
    const std::string item = text.substr(start, end - start);
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos && !item.empty() &&
        (std::isdigit(static_cast<unsigned char>(item[0])) || item[0] == '.')) {
      out.emplace_back("all", parse_number(key, item));
    } else {
      if (eq == std::string::npos || eq == 0)
        throw InputError(key, "expected NAME=VALUE, got \"" + item + "\"");
      out.emplace_back(item.substr(0, eq),
                       parse_number(key + " " + item.substr(0, eq), item.substr(eq + 1)));
    }
    start = end + 1;
  }
  return out;
}

/// Runs `body` and turns an InputError into "<tool>: <message>" on stderr and exit code 2.
template <class Body>
int run_main(const char* tool, Body body) {
  try {
    return body();
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s: %s\n", tool, e.what());
    return 2;
  }
}

}  // namespace exo::cli
