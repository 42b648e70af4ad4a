// The `evaluation.robustness` section (study/robustness.h runs it), apart so that the evaluation's options can hold
// it without the robustness run.
#pragma once

#include <optional>
#include <string>

#include "core/fields.h"

namespace exo::study {

/// The `evaluation.robustness` section, its fields declared once (core/fields.h).
struct RobustnessOptions {
  bool enabled = true;           ///< false: the stage runs nothing and says so (robustness.json {enabled: false}).
  int episodes = 10;             ///< rollouts per condition and test.
  double long_duration = 30;     ///< [s]
  double block = 10;             ///< [s] the long walk's blocks.
  double offset_scale = 4;       ///< × training.env.offset_std.
  double push_fraction = 0.1;    ///< of body weight.
  double push_duration = 0.2;    ///< [s]
  double push_earliest = 3, push_latest = 7;  ///< [s] the push's start range.
  double recovery_tolerance = 0.1;  ///< recovered within this fraction of the pre-push speed.
  double recovery_window = 1.0;     ///< [s] the forward average of the speed (about one stride).
  double recovery_pre_window = 2.0;  ///< [s] before the push, the pre-push speed's average.

  template <class A>
  void describe(A& a) {
    a.field("enabled", enabled, "run the walks (false: the robustness stage records that none were run)");
    a.field("episodes", episodes, "rollouts per condition and test", in_range(1, 10000));
    a.field("long_duration", long_duration, "the long walk", unit("s"), in_range(0, 3600, kOpenMin));
    a.field("block", block, "the long walk's blocks for per-block metrics", unit("s"), in_range(0, 3600, kOpenMin));
    a.field("offset_scale", offset_scale, "start offsets of the perturbed starts, × training.env.offset_std",
            unit("1"), in_range(0, 1000));
    a.field("push_fraction", push_fraction, "the push's horizontal force, a fraction of body weight", unit("1"),
            in_range(0, 10));
    a.field("push_duration", push_duration, "how long the push acts", unit("s"), in_range(0, 100, kOpenMin));
    a.field("push_earliest", push_earliest, "earliest start of the push", unit("s"), in_range(0, 3600));
    a.field("push_latest", push_latest, "latest start of the push", unit("s"), in_range(0, 3600));
    a.field("recovery_tolerance", recovery_tolerance, "recovered within this fraction of the pre-push speed",
            unit("1"), in_range(0, 10, kOpenMin));
    a.field("recovery_window", recovery_window, "the forward average of the speed after the push", unit("s"),
            in_range(0, 100, kOpenMin));
    a.field("recovery_pre_window", recovery_pre_window, "the average of the speed before the push", unit("s"),
            in_range(0, 100, kOpenMin));
  }
  /// An "expected …, got …" message for an inconsistent set (push_latest < push_earliest, block > long_duration, a
  /// push or its recovery window past `duration`, the evaluation's), else nullopt.
  std::optional<std::string> validate(double duration) const;
};

}  // namespace exo::study
