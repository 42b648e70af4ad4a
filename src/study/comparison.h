// The metrics stage's comparison: every condition of an evaluation (rollouts.h5: /healthy, /pathological,
// /corrected) against the healthy reference — MSE, MAE and the dissimilarity under the time, gait-cycle and DTW
// alignments (definitions in src/metrics/comparison.h and docs/metrics.md), plus gait measures per condition —
// into metrics.h5 (per rollout and mean ± SD) and the metrics.json tree.
//
// Also Table 2 (metrics/patient_outcomes.h: metabolic cost, the exoskeleton's work and torque per driven joint,
// symmetry, gait-cycle RMSE per joint, kinematics) per condition under `table2`, and the per-feature terms of the
// MSE and the standardised MSE per alignment and condition under `feature_breakdown` (docs/metrics.md).
//
// The fixed comparison window: `window`, else the evaluation's episode duration (rollouts.h5 root attribute
// `duration`), else the longest episode; a rollout that fell is held to it. The reference is the healthy rollouts
// that walked the whole window; a healthy fall is reported loudly (stderr and the tree's `reference.warning`).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/fields.h"
#include "core/node.h"
#include "io/hdf5.h"
#include "io/provenance.h"
#include "metrics/comparison.h"
#include "model/model_spec.h"
#include "sim/sim.h"

namespace exo::study {

/// The seconds every study-level comparison and figure skips at the start of an episode (the reflex gait's start
/// transient) unless the config says otherwise: the one default of metrics.skip_initial and render.skip_initial.
inline constexpr double kSkipInitial = 2.0;

/// The `metrics` section, its fields declared once (core/fields.h).
struct MetricsOptions {
  double skip_initial = kSkipInitial;  ///< [s]
  double window = 0;                   ///< [s] the comparison window's end; 0: the evaluation's duration.
  metrics::Alignment table_alignment = metrics::Alignment::kTime;  ///< fills Table 1.
  metrics::GrfNormalisation grf_normalisation = metrics::GrfNormalisation::kBodyWeight;
  double dtw_band = metrics::DtwOptions{}.band_fraction;  ///< Sakoe–Chiba band fraction.

  template <class A>
  void describe(A& a) {
    a.field("skip_initial", skip_initial,
            "seconds dropped at the start of every episode (the reflex gait's start transient)", unit("s"),
            in_range(0, 3600));
    a.field("window", window,
            "the fixed comparison window's end (every rollout compared over [skip_initial, window]; one that fell "
            "held to it); absent or 0: the evaluation's episode duration",
            unit("s"), in_range(0, 3600));
    a.field("table_alignment", table_alignment, "the alignment whose values fill Table 1 (all three are computed)",
            one_of(metrics::kAlignmentNames));
    a.field("grf_normalisation", grf_normalisation, "scaling of the ground-contact-force term of the dissimilarity",
            one_of(metrics::kGrfNormalisationNames));
    a.field("dtw_band", dtw_band, "Sakoe–Chiba band of the DTW alignment, as a fraction of the longer series",
            unit("1"), in_range(0, 1, kOpenMin));
  }
  /// Table 2's torque limit [N·m]: the sim's clamp of the exoskeleton's torque. Not a `metrics` key: the metrics
  /// stage sets it from `model.simulation.exo_torque_limit` (load_sim_options); make_metrics_options leaves the
  /// SimOptions default.
  double exo_torque_limit = sim::SimOptions{}.exo_torque_limit;
};

/// The keys of MetricsOptions as written in pipeline.yaml.
const std::vector<std::string>& metrics_option_keys();
/// Reads the `metrics` section (unknown keys and values are an InputError naming the key).
MetricsOptions make_metrics_options(const Node& section);

/// Writes one value list per metric of `rows` (one row per rollout, summarised in `summary`) under `group` of `w`
/// (units and mean/sd/n attributes) and into `json` as metrics.json's entries {mean, sd, n, missing, units,
/// rollouts}.
void write_named(io::H5Writer& w, const std::string& group, const std::vector<std::vector<metrics::NamedValue>>& rows,
                 const std::vector<metrics::NamedStat>& summary, Node& json);

/// The comparison settings of the metrics stage for `spec`'s body mass: `options`' skip, GRF scaling and DTW band,
/// the fixed window `window` [s] (0: none).
metrics::ComparisonOptions comparison_options(const model::ModelSpec& spec, const MetricsOptions& options,
                                              double window);

/// Compares the rollouts of `rollouts_path` (header comment), writes metrics.h5 to `h5_path` with `provenance`
/// and returns the metrics.json tree. Throws InputError without a /healthy group, std::runtime_error when every
/// healthy rollout fell, StopRequested when `stop` returns true.
Node compare_rollouts(const model::ModelSpec& spec, const std::string& rollouts_path, const MetricsOptions& options,
                      const std::string& h5_path, const io::Provenance& provenance,
                      const std::function<bool()>& stop);

}  // namespace exo::study
