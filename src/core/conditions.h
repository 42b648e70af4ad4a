// The study's conditions, in report order: the one list every module names them by (the evaluation writes
// them, metrics and render read them, the report tabulates them). healthy is the reference.
#pragma once

#include <array>

namespace exo {

/// healthy: the healthy subject, no exoskeleton; pathological: the patient, no exoskeleton; corrected: the
/// patient with the trained exoskeleton policy.
inline constexpr std::array<const char*, 3> kConditions = {"healthy", "pathological", "corrected"};

}  // namespace exo
