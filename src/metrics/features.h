// Feature matrices taken from trajectories, and the error and summary primitives every metric
// is built from.
//
// Definitions (used by comparison.h and gait.h; restated in docs/metrics.md):
// - A feature matrix X is samples × F (rows = time samples or gait-cycle points, columns =
//   features).
// - MSE(X, Y) = (1/T) Σ_t Σ_f (X_tf − Y_tf)²: summed over the F features, averaged over the T
//   rows (paper: "calculated by summing all feature terms", averaged over timesteps). A constant
//   offset c on every feature gives F·c²; on a single feature, c².
// - MAE(X, Y) = (1/T) Σ_t Σ_f |X_tf − Y_tf| (F·|c| and |c| for the same offsets).
// - standardised MSE(X, Y; μ, σ) = MSE of the z-scores z = (x − μ_f)/σ_f
//   = (1/T) Σ_t Σ_f ((X_tf − Y_tf)/σ_f)², with μ, σ the healthy reference's per-feature mean and
//   population standard deviation over all its samples (σ floored at `min_std`, so that a
//   constant feature cannot divide by zero). μ cancels in the difference.
// - Stat over rollouts: mean and sample standard deviation (n − 1 in the denominator; 0 when
//   n = 1) of the finite values; non-finite values (for example a rollout without a complete
//   stride) are left out and counted.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/trajectory.h"

namespace exo::metrics {

/// One feature: a column of a named block of a Trajectory (block "q", column "knee_angle_r").
struct Feature {
  std::string block;   ///< a kTrajectoryBlocks name or an extra block's name.
  std::string column;  ///< a column of that block.
};

/// The 7 joint angles in rad (pelvis_tilt and the six leg angles; pelvis_tx and pelvis_ty are
/// positions in m and are left out): the features of the paper's joint MSE and MAE.
std::vector<Feature> joint_angle_features();
/// The "full joint trajectories" of the standardised MSE: all q columns except pelvis_tx (the
/// forward position grows without bound) and all 9 qdot columns — the 17 non-translational state
/// features of the observation.
std::vector<Feature> full_joint_features();
/// trunk_velocity x, y, z [m/s].
std::vector<Feature> trunk_velocity_features();
/// grf_r x, y, z then grf_l x, y, z [N].
std::vector<Feature> grf_features();

/// The block of `t` called `name` (a named block or an extra), or nullptr.
const Block* find_block(const Trajectory& t, const std::string& name);

/// samples × features.size() matrix of the selected columns. Throws InputError naming the block and
/// column when one is missing or empty.
RowMatrix extract_features(const Trajectory& t, const std::vector<Feature>& features);

/// MSE(X, Y) as defined above; X and Y of equal shape with ≥ 1 row.
double mean_squared_error(const RowMatrix& x, const RowMatrix& y);
/// MAE(X, Y) as defined above.
double mean_absolute_error(const RowMatrix& x, const RowMatrix& y);
/// Standardised MSE with per-feature standard deviations `sd` (length = columns; entries > 0).
double standardised_mse(const RowMatrix& x, const RowMatrix& y, const Eigen::RowVectorXd& sd);

/// Per-feature mean and population standard deviation over all rows of all matrices (z-scoring
/// statistics).
struct FeatureStats {
  Eigen::RowVectorXd mean;  ///< per feature, in the feature's units.
  Eigen::RowVectorXd sd;    ///< per feature, floored at min_std.
};
/// Pooled statistics of `data` (≥ 1 row in total, equal column counts); sd floored at `min_std` (>
/// 0).
FeatureStats compute_feature_stats(const std::vector<RowMatrix>& data, double min_std = 1e-6);
/// (x − mean) / sd row by row.
RowMatrix standardise(const RowMatrix& x, const FeatureStats& stats);

/// Mean ± SD of one quantity over rollouts.
struct Stat {
  double mean = 0;  ///< mean of the finite values (NaN if there are none).
  double sd = 0;    ///< sample standard deviation (n − 1); 0 for n = 1; NaN if n = 0.
  int n = 0;        ///< finite values used.
  int missing = 0;  ///< non-finite values left out.
};
/// Stat of `values`.
Stat compute_stat(const std::vector<double>& values);

/// A named scalar with units, for generic tables (metrics.json, report.h5).
struct NamedValue {
  std::string name;   ///< snake_case key ("stride_time_r").
  std::string units;  ///< UDUNITS-style ("s", "m/s", "1", "%").
  double value = 0;
};
/// A named Stat with units.
struct NamedStat {
  std::string name;
  std::string units;
  Stat stat;
};
/// Per-name Stat over rollouts; every row must list the same names in the same order.
std::vector<NamedStat> summarise(const std::vector<std::vector<NamedValue>>& rows);

}  // namespace exo::metrics
