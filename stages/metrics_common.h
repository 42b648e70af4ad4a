// Shared by exo-metrics and exo-report: the conditions of an evaluation (JSON leaves: core/node.h number_node, ...).
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

#include "core/node.h"

namespace exo::stages {

/// Conditions of rollouts.h5, in report order (healthy is the reference).
inline constexpr const char* kConditions[] = {"healthy", "pathological", "corrected"};

}  // namespace exo::stages
