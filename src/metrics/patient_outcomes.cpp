#include "metrics/patient_outcomes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/error.h"
#include "metrics/comparison.h"

namespace exo::metrics {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDegrees = 180.0 / std::numbers::pi;

/* the mean of the finite values (NaN when none) */
double mean_of(const std::vector<double>& v) { return compute_stat(v).mean; }

/* the leg ("_r" / "_l" suffix) of a coordinate: 0 right, 1 left */
int leg_of(const std::string& coordinate) {
  const auto ends = [&](const char* s) {
    return coordinate.size() > 2 && coordinate.compare(coordinate.size() - 2, 2, s) == 0;
  };
  if (ends("_r")) return 0;
  if (ends("_l")) return 1;
  throw InputError("exo_coordinates",
                   "expected a coordinate ending in _r or _l, got \"" + coordinate + "\"");
}

/* the first row with time >= t_from */
Eigen::Index first_row(const Eigen::VectorXd& time, double t_from) {
  return std::lower_bound(time.data(), time.data() + time.size(), t_from) - time.data();
}

/* pelvis_tx at the instants `at` */
Eigen::VectorXd pelvis_at(const Trajectory& t, const std::vector<double>& at) {
  RowMatrix x = t.q.values.col(t.q.column("q", "pelvis_tx"));
  RowMatrix out;
  interpolate_rows(
      t.time, x, Eigen::Map<const Eigen::VectorXd>(at.data(), static_cast<Eigen::Index>(at.size())),
      out);
  return out.col(0);
}

/* mean step length of the strides of one leg: pelvis travel from the other foot's last heel strike
 * inside the stride to its end */
double step_length(const Trajectory& t, const std::vector<Stride>& strides,
                   const std::vector<double>& other_strikes) {
  std::vector<double> from, to;
  for (const Stride& s : strides) {
    double last = kNaN;
    for (double h : other_strikes)
      if (h > s.start && h < s.end) last = h;
    if (std::isfinite(last)) from.push_back(last), to.push_back(s.end);
  }
  if (from.empty()) return kNaN;
  const Eigen::VectorXd a = pelvis_at(t, from), b = pelvis_at(t, to);
  return (b - a).mean();
}

double stance_time(const std::vector<Stride>& strides) {
  std::vector<double> v;
  for (const Stride& s : strides)
    if (std::isfinite(s.toe_off)) v.push_back(s.toe_off - s.start);
  return mean_of(v);
}

/* the largest −knee_angle from toe-off to the stride's end, per stride with a toe-off [rad] */
void swing_flexion(const Trajectory& t, const std::string& knee, const std::vector<Stride>& strides,
                   std::vector<double>& out) {
  const Eigen::VectorXd q = t.q.values.col(t.q.column("q", knee));
  for (const Stride& s : strides) {
    if (!std::isfinite(s.toe_off)) continue;
    double m = -std::numeric_limits<double>::infinity();
    for (Eigen::Index k = first_row(t.time, s.toe_off); k < t.samples() && t.time[k] <= s.end; ++k)
      m = std::max(m, -q[k]);
    if (std::isfinite(m)) out.push_back(m);
  }
}

const std::vector<Feature> kRightCycle = {
    {"q", "pelvis_tilt"}, {"q", "hip_flexion_r"}, {"q", "knee_angle_r"}, {"q", "ankle_angle_r"}};
const std::vector<Feature> kLeftCycle = {
    {"q", "hip_flexion_l"}, {"q", "knee_angle_l"}, {"q", "ankle_angle_l"}};

/* the RMSE of each cycle joint [deg], both legs pooled (definitions in the header) */
void cycle_rmse(const Trajectory& t, const GaitEvents& ev, const CycleReference& ref, int points,
                PatientOutcomes& p) {
  p.rmse_pelvis_tilt = p.rmse_hip = p.rmse_knee = p.rmse_ankle = kNaN;
  if (ev.strides_r.empty()) return;
  const RowMatrix r = mean_cycle(t.time, extract_features(t, kRightCycle), ev.strides_r, points);
  if (r.rows() != ref.right.rows()) return;
  const Eigen::RowVectorXd se_r = (r - ref.right).array().square().colwise().sum();
  p.rmse_pelvis_tilt = kDegrees * std::sqrt(se_r[0] / static_cast<double>(points));
  if (ev.strides_l.empty()) return;
  const RowMatrix l = mean_cycle(t.time, extract_features(t, kLeftCycle), ev.strides_l, points);
  if (l.rows() != ref.left.rows()) return;
  const Eigen::RowVectorXd se_l = (l - ref.left).array().square().colwise().sum();
  double* out[3] = {&p.rmse_hip, &p.rmse_knee, &p.rmse_ankle};
  for (int j = 0; j < 3; ++j)
    *out[j] = kDegrees * std::sqrt((se_r[j + 1] + se_l[j]) / (2.0 * static_cast<double>(points)));
}

}  // namespace

std::optional<std::string> PatientOptions::validate() const {
  if (!(torque_limit > 0 && std::isfinite(torque_limit)))
    return "torque_limit: expected a torque > 0 N·m, got " + std::to_string(torque_limit);
  if (!(limit_tolerance >= 0))
    return "limit_tolerance: expected a torque >= 0 N·m, got " + std::to_string(limit_tolerance);
  return gait.validate();
}

ExoJoint compute_exo_joint(const Trajectory& t, const std::string& coordinate,
                           const std::vector<Stride>& strides, double t_from,
                           const PatientOptions& o) {
  if (auto e = o.validate()) throw InputError("patient options", *e);
  ExoJoint j;
  if (t.exo_torque.empty()) return j;  // no exoskeleton: no torque, no work
  const Eigen::VectorXd tau =
      t.exo_torque.values.col(t.exo_torque.column("exo_torque", coordinate));
  const Eigen::VectorXd omega = t.qdot.values.col(t.qdot.column("qdot", coordinate));
  const Eigen::VectorXd power = tau.cwiseProduct(omega);
  const Eigen::VectorXd pos = power.cwiseMax(0.0), neg = power.cwiseMin(0.0);
  std::vector<double> wp, wn;
  for (const Stride& s : strides) {
    wp.push_back(integrate_linear(t.time, pos, s.start, s.end) / o.gait.body_mass);
    wn.push_back(integrate_linear(t.time, neg, s.start, s.end) / o.gait.body_mass);
  }
  j.positive_work = mean_of(wp);
  j.negative_work = mean_of(wn);
  const Eigen::Index first = first_row(t.time, t_from), n = t.samples() - first;
  if (n <= 0) {
    j.mean_abs_torque = j.peak_abs_torque = j.limit_fraction = kNaN;
    return j;
  }
  const Eigen::ArrayXd a = tau.tail(n).cwiseAbs().array();
  j.mean_abs_torque = a.mean();
  j.peak_abs_torque = a.maxCoeff();
  j.limit_fraction = static_cast<double>((a >= o.torque_limit - o.limit_tolerance).count()) /
                     static_cast<double>(n);
  return j;
}

CycleReference make_cycle_reference(const std::vector<Trajectory>& healthy, const GaitOptions& o) {
  CycleReference r;
  const CycleProfile right = compute_cycle_profile(healthy, kRightCycle, "r", o);
  const CycleProfile left = compute_cycle_profile(healthy, kLeftCycle, "l", o);
  if (right.rollouts > 0) r.right = right.mean;
  if (left.rollouts > 0) r.left = left.mean;
  return r;
}

PatientOutcomes compute_patient_outcomes(const Trajectory& t, const GaitMetrics& gait,
                                         double metabolic_cost, const CycleReference& reference,
                                         const PatientOptions& o) {
  if (auto e = o.validate()) throw InputError("patient options", *e);
  if (auto e = validate(t)) throw InputError("rollout", *e);
  if (t.samples() < 2 || t.q.empty())
    throw InputError("rollout", "expected recorded coordinates with at least 2 samples");
  const double t_from = t.time[0] + o.gait.skip_initial;
  const GaitEvents ev =
      compute_gait_events(t, o.gait.body_mass * o.gait.gravity, o.gait.events, t_from);
  PatientOutcomes p;
  p.metabolic_cost = metabolic_cost;
  p.cost_of_transport = gait.cost_of_transport;
  p.stride_length = gait.stride_length;
  p.stride_time = gait.stride_time;
  p.peak_grf_si = gait.symmetry.peak_grf_si;
  for (const std::string& c : o.exo_coordinates)
    p.exo.push_back(
        compute_exo_joint(t, c, leg_of(c) == 0 ? ev.strides_r : ev.strides_l, t_from, o));
  p.step_length_r = step_length(t, ev.strides_r, ev.left.heel_strikes);
  p.step_length_l = step_length(t, ev.strides_l, ev.right.heel_strikes);
  p.step_length_si = symmetry_index(p.step_length_r, p.step_length_l);
  p.stance_time_r = stance_time(ev.strides_r);
  p.stance_time_l = stance_time(ev.strides_l);
  p.stance_time_si = symmetry_index(p.stance_time_r, p.stance_time_l);
  cycle_rmse(t, ev, reference, o.gait.cycle_points, p);
  std::vector<double> flexion;
  swing_flexion(t, "knee_angle_r", ev.strides_r, flexion);
  swing_flexion(t, "knee_angle_l", ev.strides_l, flexion);
  p.peak_knee_flexion_swing = kDegrees * mean_of(flexion);
  return p;
}

std::vector<NamedValue> PatientOutcomes::named(const PatientOptions& o) const {
  std::vector<NamedValue> v = {{"metabolic_cost", "W/kg", metabolic_cost},
                               {"cost_of_transport", "J/(kg m)", cost_of_transport}};
  for (std::size_t k = 0; k < exo.size() && k < o.exo_coordinates.size(); ++k) {
    const std::string p = "exo_" + o.exo_coordinates[k] + "_";
    const ExoJoint& j = exo[k];
    v.push_back({p + "positive_work", "J/kg", j.positive_work});
    v.push_back({p + "negative_work", "J/kg", j.negative_work});
    v.push_back({p + "mean_abs_torque", "N*m", j.mean_abs_torque});
    v.push_back({p + "peak_abs_torque", "N*m", j.peak_abs_torque});
    v.push_back({p + "limit_fraction", "1", j.limit_fraction});
  }
  const std::vector<NamedValue> rest = {{"peak_grf_si", "%", peak_grf_si},
                                        {"step_length_r", "m", step_length_r},
                                        {"step_length_l", "m", step_length_l},
                                        {"step_length_si", "%", step_length_si},
                                        {"stance_time_r", "s", stance_time_r},
                                        {"stance_time_l", "s", stance_time_l},
                                        {"stance_time_si", "%", stance_time_si},
                                        {"rmse_pelvis_tilt", "deg", rmse_pelvis_tilt},
                                        {"rmse_hip", "deg", rmse_hip},
                                        {"rmse_knee", "deg", rmse_knee},
                                        {"rmse_ankle", "deg", rmse_ankle},
                                        {"peak_knee_flexion_swing", "deg", peak_knee_flexion_swing},
                                        {"stride_length", "m", stride_length},
                                        {"stride_time", "s", stride_time}};
  v.insert(v.end(), rest.begin(), rest.end());
  return v;
}

}  // namespace exo::metrics
