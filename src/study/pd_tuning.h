// The pd_tracking baseline's tuning (the tune_pd stage, issue 26 part 2): the four PD gains of control::PdTracker
// (hip and knee, shared by both legs) chosen by CMA-ES (sim/cmaes.h, over log10 of the gains within three decades
// below each maximum, σ half a decade) for the lowest mean dissimilarity of the
// patient's rollouts from the healthy ones under the metrics stage's Table 1 alignment (metrics.table_alignment,
// time by default) over the evaluation's window: the number Table 1 reports, measured on *validation* seeds only.
//
// Validation seeds: rollout k uses gait::episode_seed(derive_seed(stage seed, "validation"), k), apart from the
// evaluate stage's reported seeds (its own stage seed); pd_tracking.h5 records them and the evaluate stage refuses
// a reported seed among them (study::check_unseen_by_tuning). The healthy reference of the cost is the healthy
// subject's rollouts on the same validation seeds (as the sweep validates); the tracked cycle is the healthy mean
// gait cycle of the expert data (study::healthy_reference_cycle), the gait GAIL imitates. Zero gains give no exo
// torque, the pathological gait: the tuning records that cost too, so the baseline's gain on validation is plain.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/fields.h"
#include "core/trajectory.h"
#include "env/exo_env.h"
#include "study/comparison.h"
#include "study/pd_tracking.h"
#include "study/subject.h"

namespace exo::study {

/// The `pd_tracking` section, its fields declared once (core/fields.h).
struct PdTuningOptions {
  int episodes = 4;                   ///< validation rollouts per candidate.
  int max_evaluations = 240;          ///< CMA-ES objective evaluations.
  int population = 8;                 ///< CMA-ES λ.
  int threads = 2;                    ///< candidates evaluated in parallel (the result does not depend on it).
  double kp_max = 400, kd_max = 40;   ///< upper bounds of the gains (lower: 0) [N·m/rad], [N·m·s/rad].
  double kp_start = 20, kd_start = 2;  ///< start of every joint's gains [N·m/rad], [N·m·s/rad].
  std::string expert;                 ///< the stage input (as written) with the healthy expert episodes.

  template <class A>
  void describe(A& a) {
    a.field("expert", expert, "the stage input (as written) with the healthy expert episodes (the tracked cycle)",
            kRequired);
    a.field("episodes", episodes, "validation rollouts per candidate gain set", in_range(1, 1000));
    a.field("max_evaluations", max_evaluations, "CMA-ES objective evaluations", in_range(1, 100000));
    a.field("population", population, "CMA-ES population (λ)", in_range(2, 1000));
    a.field("threads", threads, "candidates evaluated in parallel (does not change the result)",
            in_range(1, 256));
    a.field("kp_max", kp_max, "upper bound of the proportional gains", unit("N·m/rad"), in_range(0, 1e5, kOpenMin));
    a.field("kd_max", kd_max, "upper bound of the derivative gains", unit("N·m·s/rad"), in_range(0, 1e4, kOpenMin));
    a.field("kp_start", kp_start, "start of the proportional gains (hip and knee)", unit("N·m/rad"),
            in_range(0, 1e5));
    a.field("kd_start", kd_start, "start of the derivative gains (hip and knee)", unit("N·m·s/rad"),
            in_range(0, 1e4));
  }
  /// An "expected …, got …" message when the start lies outside the bounds, else nullopt.
  std::optional<std::string> validate() const;
};

/// Reads the `pd_tracking` section (unknown keys and values are an InputError naming the key; a start outside the
/// bounds is one at the section).
PdTuningOptions make_pd_tuning_options(const Node& section);

/// What the tuning works with.
struct PdTuningInputs {
  const Subject* healthy = nullptr;
  const Subject* patient = nullptr;
  env::ExoEnvOptions env;          ///< the evaluation's env (its episode duration is the comparison window).
  MetricsOptions metrics;          ///< the comparison (alignment: table_alignment).
  std::vector<Trajectory> expert;  ///< the healthy expert episodes (the tracked cycle).
  std::uint64_t seed = 0;          ///< the stage seed.
  /// CMA-ES's working directory (sim::CmaesOptions::working_dir: where c-cmaes writes its parameter and error
  /// files), an existing folder; the stage gives its own folder, never the process's working directory.
  std::string work_dir;
};

/// The tuning's result.
struct PdTuningResult {
  PdTracking pd;                 ///< the tracked cycle, the best gains and the validation seeds.
  double cost = 0;               ///< the best mean validation dissimilarity.
  double start_cost = 0;         ///< the same at the start gains.
  double zero_cost = 0;          ///< the same at zero gains (no exo torque: the pathological gait).
  int evaluations = 0;
  int falls = 0;                 ///< validation rollouts of the best gains that fell.
};

/// The validation seeds of a tune_pd stage seeded `stage_seed` (header comment).
std::vector<std::uint64_t> pd_validation_seeds(std::uint64_t stage_seed, int episodes);

/// The mean validation dissimilarity of `pd` (header comment) and, in `falls` when set, its falls.
double pd_validation_cost(const PdTuningInputs& in, const metrics::Reference& reference, const PdTracking& pd,
                          int episodes, int* falls = nullptr);

/// Tunes the gains (header comment). Throws StopRequested when `stop` returns true (checked per candidate),
/// std::runtime_error when every healthy validation rollout fell.
PdTuningResult tune_pd_tracking(const PdTuningInputs& in, const PdTuningOptions& options,
                                const std::function<bool()>& stop);

}  // namespace exo::study
