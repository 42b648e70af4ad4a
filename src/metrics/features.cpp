#include "metrics/features.h"

#include <cmath>
#include <limits>

#include "core/error.h"

namespace exo::metrics {

std::vector<Feature> joint_angle_features() {
  return {{"q", "pelvis_tilt"},   {"q", "hip_flexion_r"}, {"q", "knee_angle_r"},
          {"q", "ankle_angle_r"}, {"q", "hip_flexion_l"}, {"q", "knee_angle_l"},
          {"q", "ankle_angle_l"}};
}

std::vector<Feature> full_joint_features() {
  std::vector<Feature> f;
  for (const char* c : kTrajectoryCoordinates)
    if (std::string(c) != "pelvis_tx") f.push_back({"q", c});
  for (const char* c : kTrajectoryCoordinates) f.push_back({"qdot", c});
  return f;
}

std::vector<Feature> trunk_velocity_features() {
  return {{"trunk_velocity", "x"}, {"trunk_velocity", "y"}, {"trunk_velocity", "z"}};
}

std::vector<Feature> grf_features() {
  return {{"grf_r", "x"}, {"grf_r", "y"}, {"grf_r", "z"},
          {"grf_l", "x"}, {"grf_l", "y"}, {"grf_l", "z"}};
}

const Block* find_block(const Trajectory& t, const std::string& name) {
  for (const auto& [known, member] : kTrajectoryBlocks)
    if (name == known) return &(t.*member);
  return t.find_extra(name);
}

RowMatrix extract_features(const Trajectory& t, const std::vector<Feature>& features) {
  RowMatrix x(t.samples(), static_cast<Eigen::Index>(features.size()));
  for (std::size_t f = 0; f < features.size(); ++f) {
    const Block* b = find_block(t, features[f].block);
    if (!b || b->empty())
      throw InputError(features[f].block, "expected a recorded block for feature " +
                                              features[f].block + "." + features[f].column +
                                              ", got none");
    const int c = b->column(features[f].block, features[f].column);
    x.col(static_cast<Eigen::Index>(f)) = b->values.col(c);
  }
  return x;
}

double mean_squared_error(const RowMatrix& x, const RowMatrix& y) {
  EXO_DEMAND(x.rows() == y.rows() && x.cols() == y.cols() && x.rows() > 0,
             "MSE needs equal, non-empty shapes");
  return (x - y).squaredNorm() / static_cast<double>(x.rows());
}

double mean_absolute_error(const RowMatrix& x, const RowMatrix& y) {
  EXO_DEMAND(x.rows() == y.rows() && x.cols() == y.cols() && x.rows() > 0,
             "MAE needs equal, non-empty shapes");
  return (x - y).cwiseAbs().sum() / static_cast<double>(x.rows());
}

double standardised_mse(const RowMatrix& x, const RowMatrix& y, const Eigen::RowVectorXd& sd) {
  EXO_DEMAND(x.rows() == y.rows() && x.cols() == y.cols() && x.rows() > 0,
             "MSE needs equal, non-empty shapes");
  EXO_DEMAND(sd.size() == x.cols() && (sd.array() > 0).all(), "one positive sd per feature");
  return ((x - y).array().rowwise() / sd.array()).matrix().squaredNorm() /
         static_cast<double>(x.rows());
}

FeatureStats compute_feature_stats(const std::vector<RowMatrix>& data, double min_std) {
  EXO_DEMAND(!data.empty() && min_std > 0, "feature stats need data and min_std > 0");
  const Eigen::Index f = data.front().cols();
  Eigen::RowVectorXd sum = Eigen::RowVectorXd::Zero(f);
  double n = 0;
  for (const auto& m : data) {
    EXO_DEMAND(m.cols() == f, "equal feature counts");
    sum += m.colwise().sum();
    n += static_cast<double>(m.rows());
  }
  EXO_DEMAND(n > 0, "feature stats need at least one sample");
  FeatureStats s;
  s.mean = sum / n;
  Eigen::RowVectorXd sq = Eigen::RowVectorXd::Zero(f);
  for (const auto& m : data) sq += (m.rowwise() - s.mean).array().square().matrix().colwise().sum();
  s.sd = (sq / n).cwiseSqrt().cwiseMax(min_std);
  return s;
}

RowMatrix standardise(const RowMatrix& x, const FeatureStats& stats) {
  EXO_DEMAND(x.cols() == stats.mean.size(), "standardise: feature count");
  return ((x.rowwise() - stats.mean).array().rowwise() / stats.sd.array()).matrix();
}

Stat compute_stat(const std::vector<double>& values) {
  Stat s;
  double sum = 0;
  for (double v : values) {
    if (std::isfinite(v)) {
      sum += v;
      ++s.n;
    } else {
      ++s.missing;
    }
  }
  if (s.n == 0) {
    s.mean = s.sd = std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  s.mean = sum / s.n;
  double sq = 0;
  for (double v : values)
    if (std::isfinite(v)) sq += (v - s.mean) * (v - s.mean);
  s.sd = s.n > 1 ? std::sqrt(sq / (s.n - 1)) : 0.0;
  return s;
}

std::vector<NamedStat> summarise(const std::vector<std::vector<NamedValue>>& rows) {
  std::vector<NamedStat> out;
  if (rows.empty()) return out;
  const auto& first = rows.front();
  std::vector<double> column(rows.size());
  for (std::size_t k = 0; k < first.size(); ++k) {
    for (std::size_t r = 0; r < rows.size(); ++r) {
      EXO_DEMAND(rows[r].size() == first.size() && rows[r][k].name == first[k].name,
                 "summarise: rows must list the same names");
      column[r] = rows[r][k].value;
    }
    out.push_back({first[k].name, first[k].units, compute_stat(column)});
  }
  return out;
}

}  // namespace exo::metrics
