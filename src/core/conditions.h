// The study's conditions, in report order: the one table every module names them by (the evaluation runs and
// writes them, metrics and render read the ones a rollouts.h5 holds, the report tabulates them). healthy is the
// reference. A condition is a subject and what drives the exoskeleton; adding one is a row here and, for a new
// kind of drive, its case in the evaluation (study/evaluation.cpp; docs/contributing.md).
#pragma once

#include <array>
#include <cstddef>
#include <utility>

namespace exo {

/// Which subject walks in a condition.
enum class ConditionSubject { kHealthy, kPatient };
/// What drives the exoskeleton: nothing (no exo torque), the trained policy's mean action, or the non-learning
/// baseline's PD tracking of the healthy gait cycle (control/pd_tracking.h).
enum class ConditionDrive { kNone, kPolicy, kPdTracking };

/// One condition: its name (the rollouts.h5 group, metrics.json key and figure legend), subject and drive.
struct Condition {
  const char* name;
  ConditionSubject subject;
  ConditionDrive drive;
  const char* description;  ///< one line, for documents.
};

inline constexpr std::array<Condition, 4> kConditionTable = {{
    {"healthy", ConditionSubject::kHealthy, ConditionDrive::kNone, "the healthy subject, no exoskeleton"},
    {"pathological", ConditionSubject::kPatient, ConditionDrive::kNone, "the patient, no exoskeleton"},
    {"corrected", ConditionSubject::kPatient, ConditionDrive::kPolicy, "the patient with the trained exoskeleton policy"},
    {"pd_tracking", ConditionSubject::kPatient, ConditionDrive::kPdTracking,
     "the patient with the exoskeleton tracking the healthy gait cycle (PD, phase from heel strikes)"},
}};

namespace conditions_detail {
template <std::size_t... I>
constexpr std::array<const char*, sizeof...(I)> names(std::index_sequence<I...>) {
  return {kConditionTable[I].name...};
}
}  // namespace conditions_detail

/// The conditions' names in report order (kConditionTable's).
inline constexpr std::array<const char*, kConditionTable.size()> kConditions =
    conditions_detail::names(std::make_index_sequence<kConditionTable.size()>{});

/// The colours figures draw the conditions in, by position in kConditionTable (matplotlib's tab10, cycled), with
/// their names for captions.
struct ConditionColour {
  const char* hex;
  const char* name;
};
inline constexpr std::array<ConditionColour, 6> kConditionPalette = {{{"#1f77b4", "blue"},
                                                                      {"#ff7f0e", "orange"},
                                                                      {"#2ca02c", "green"},
                                                                      {"#d62728", "red"},
                                                                      {"#9467bd", "purple"},
                                                                      {"#8c564b", "brown"}}};
/// The colour of the condition at `index` of kConditionTable.
constexpr const ConditionColour& condition_colour(std::size_t index) {
  return kConditionPalette[index % kConditionPalette.size()];
}

}  // namespace exo
