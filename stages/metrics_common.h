// Shared by exo-metrics and exo-report: the conditions of an evaluation and JSON helpers for metric trees.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

#include "core/node.h"

namespace exo::stages {

/// Conditions of rollouts.h5, in report order (healthy is the reference).
inline constexpr const char* kConditions[] = {"healthy", "pathological", "corrected"};

/// A JSON number node (null for NaN/inf), for trees emitted with to_json.
inline Node json_number(double v) {
  if (!std::isfinite(v)) return Node::make_null({}, "");
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return Node::make_scalar(buf, false, {}, "");
}

/// A JSON string node.
inline Node json_string(const std::string& s) { return Node::make_scalar(s, true, {}, ""); }

}  // namespace exo::stages
