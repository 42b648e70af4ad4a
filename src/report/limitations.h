// The run report's last section, "Limitations", and the study summary's: every sentence filled from what the report
// stage read (metrics.json, the training section and the training log as the report stage resolved them, the
// model's coordinates, a study summary's seeds); nothing is said that these do not hold. Pure functions; the report
// stage (app/report_facts.h) gathers the facts.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/node.h"

namespace exo::report {

/// What the train stage ran with (the PPO rollout, return normalisation, the discriminator), beside the settings the
/// paper is compared with.
struct TrainingFacts {
  std::string source;               ///< where the values were read, one phrase ("the training section of ...").
  std::int64_t n_steps = 0;         ///< PPO steps per environment per iteration.
  std::int64_t envs = 0;            ///< parallel environments.
  std::int64_t epochs = 0;          ///< PPO passes over a rollout.
  bool normalize_rewards = false;   ///< rewards scaled by the running return SD.
  bool discriminator = false;       ///< the reward has a discriminator term (GAIL on).
  std::string discriminator_input;  ///< what D scores: "state", "next_state", "transition".
  std::optional<std::int64_t> training_seed;  ///< training.seed; absent: the stage's own seed.
  /* the settings compared with: SB3's PPO defaults (the paper gives neither) and the paper's D(s) */
  std::int64_t reference_n_steps = 0;
  std::int64_t reference_epochs = 0;
  std::string reference_discriminator_input;
};

/// The model's degrees of freedom.
struct ModelFacts {
  std::string name;                      ///< the model's name ("H0914v3").
  std::vector<std::string> coordinates;  ///< generalised coordinates, in the model's order.
  bool planar = false;                   ///< every joint moves in the sagittal plane (planar, pin about z, weld).
};

/// What the Limitations section reads beyond metrics.json.
struct RunFacts {
  std::optional<TrainingFacts> training;  ///< absent: the report stage reads no training section.
  std::optional<ModelFacts> model;        ///< absent: the report stage reads no model section.
  std::string docs_root;  ///< the repository's folder relative to the report's ("../../"); empty: not linked.
};

/// How much of the time-aligned MSE's reduction from pathological to corrected is the difference between the
/// time-aligned and the gait-cycle MSE (which time alignment adds for being out of phase), from the means in
/// metrics.json's comparison.time and comparison.gait_cycle. NaN where a value is absent.
struct PhaseShare {
  double time_pathological = NAN, cycle_pathological = NAN, time_corrected = NAN, cycle_corrected = NAN;
  double gap_pathological() const { return time_pathological - cycle_pathological; }
  double gap_corrected() const { return time_corrected - cycle_corrected; }
  double reduction() const { return time_pathological - time_corrected; }
  /// (gap_pathological − gap_corrected) / reduction: NaN unless the reduction is positive.
  double share() const;
};
PhaseShare phase_share(const Node& metrics);

/// One item of a Limitations section: its text and, where it is documented, the document ("docs/training.md#...",
/// relative to the repository).
struct LimitationItem {
  std::string text;
  std::string doc;
};

/// The departures from the paper that `t` holds (rollout length and epochs, return normalisation, the
/// discriminator's input), each with its document; none when the run departs from none.
std::vector<LimitationItem> training_departures(const TrainingFacts& t);

/// The run report's items: training seeds, the phase share, the departures, what was not measured.
std::vector<LimitationItem> limitation_items(const Node& metrics, const RunFacts& facts);
/// The study summary's items (report::summarise_study's tree): the training seeds of each configuration.
std::vector<LimitationItem> study_limitation_items(const Node& summary);

/// The section ("Limitations" heading and a list) as HTML and as Markdown; a document is linked at
/// `docs_root` + its path, or named without a link when `docs_root` is empty.
std::string limitations_html(const std::vector<LimitationItem>& items, const std::string& docs_root);
std::string limitations_markdown(const std::vector<LimitationItem>& items, const std::string& docs_root);

}  // namespace exo::report
