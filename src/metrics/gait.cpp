#include "metrics/gait.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "metrics/comparison.h"

namespace exo::metrics {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double value_at(const Eigen::VectorXd& time, const Eigen::VectorXd& v, double s) {
  if (s <= time[0]) return v[0];
  const Eigen::Index n = time.size();
  if (s >= time[n - 1]) return v[n - 1];
  const Eigen::Index k = std::upper_bound(time.data(), time.data() + n, s) - time.data() - 1;
  const double w = (s - time[k]) / (time[k + 1] - time[k]);
  return (1 - w) * v[k] + w * v[k + 1];
}

double mean_of(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

/* mean over strides of max − min of each column of the resampled stride */
Eigen::RowVectorXd mean_rom(const Eigen::VectorXd& time, const RowMatrix& x,
                            const std::vector<Stride>& strides, int points) {
  Eigen::RowVectorXd sum = Eigen::RowVectorXd::Zero(x.cols());
  RowMatrix tmp;
  for (const Stride& s : strides) {
    interpolate_rows(time, x, cycle_instants(s, points), tmp);
    sum += tmp.colwise().maxCoeff() - tmp.colwise().minCoeff();
  }
  if (strides.empty()) return Eigen::RowVectorXd::Constant(x.cols(), kNaN);
  return sum / static_cast<double>(strides.size());
}

}  // namespace

double symmetry_index(double r, double l) {
  if (!std::isfinite(r) || !std::isfinite(l)) return kNaN;
  if (r + l == 0) return r == l ? 0.0 : kNaN;
  return 200.0 * std::abs(r - l) / std::abs(r + l);
}

RowMatrix mean_cycle(const Eigen::VectorXd& time, const RowMatrix& x,
                     const std::vector<Stride>& strides, int points) {
  RowMatrix sum, tmp;
  for (const Stride& s : strides) {
    interpolate_rows(time, x, cycle_instants(s, points), tmp);
    if (sum.size() == 0) {
      sum = tmp;
    } else {
      sum += tmp;
    }
  }
  if (!strides.empty()) sum /= static_cast<double>(strides.size());
  return sum;
}

std::optional<std::string> GaitOptions::validate() const {
  if (!(body_mass > 0 && std::isfinite(body_mass)))
    return "body_mass: expected a mass > 0 kg, got " + std::to_string(body_mass);
  if (!(gravity > 0)) return "gravity: expected a value > 0, got " + std::to_string(gravity);
  if (!(skip_initial >= 0))
    return "skip_initial: expected a time >= 0 s, got " + std::to_string(skip_initial);
  if (cycle_points < 2) return "cycle_points: expected >= 2, got " + std::to_string(cycle_points);
  return events.validate();
}

GaitMetrics compute_gait_metrics(const Trajectory& t, const GaitOptions& o) {
  if (auto e = o.validate()) throw InputError("gait options", *e);
  if (auto e = validate(t)) throw InputError("rollout", *e);
  if (t.samples() < 2)
    throw InputError("rollout", "expected at least 2 samples, got " + std::to_string(t.samples()));
  if (t.q.empty()) throw InputError("q", "expected recorded coordinates, got none");
  const double bw = o.body_mass * o.gravity;
  const double t0 = t.time[0];
  const GaitEvents ev = compute_gait_events(t, bw, o.events, t0 + o.skip_initial);
  const Eigen::VectorXd px = t.q.values.col(t.q.column("q", "pelvis_tx"));
  GaitMetrics g;
  g.strides_r = static_cast<int>(ev.strides_r.size());
  g.strides_l = static_cast<int>(ev.strides_l.size());

  /* window, speed, cost of transport */
  double a = t0 + o.skip_initial, b = t.time[t.samples() - 1];
  if (!ev.strides_r.empty()) a = ev.strides_r.front().start, b = ev.strides_r.back().end;
  const double travel = value_at(t.time, px, b) - value_at(t.time, px, a);
  g.walking_speed = b > a ? travel / (b - a) : kNaN;
  const Eigen::VectorXd power = total_metabolic_power(t, o.metabolic_total_column);
  g.cost_of_transport =
      (b > a && travel > 0) ? integrate_linear(t.time, power, a, b) / (o.body_mass * travel) : kNaN;

  /* stride time, length, stance, peak GRF per leg */
  const std::vector<Stride>* legs[2] = {&ev.strides_r, &ev.strides_l};
  const Block* grf[2] = {&t.grf_r, &t.grf_l};
  double* stride_time[2] = {&g.stride_time_r, &g.stride_time_l};
  double* stride_length[2] = {&g.stride_length_r, &g.stride_length_l};
  double* stance[2] = {&g.stance_r, &g.stance_l};
  double* peak[2] = {&g.peak_grf_r, &g.peak_grf_l};
  std::vector<double> all_times, all_lengths;
  for (int s = 0; s < 2; ++s) {
    std::vector<double> times, lengths, stances, peaks;
    const int fy = grf[s]->column(s == 0 ? "grf_r" : "grf_l", o.events.vertical_column);
    for (const Stride& st : *legs[s]) {
      times.push_back(st.duration());
      lengths.push_back(value_at(t.time, px, st.end) - value_at(t.time, px, st.start));
      if (std::isfinite(st.toe_off))
        stances.push_back(100.0 * (st.toe_off - st.start) / st.duration());
      double m = -std::numeric_limits<double>::infinity();
      for (Eigen::Index k = 0; k < t.samples(); ++k)
        if (t.time[k] >= st.start && t.time[k] <= st.end) m = std::max(m, grf[s]->values(k, fy));
      peaks.push_back(m / bw);
    }
    *stride_time[s] = mean_of(times);
    *stride_length[s] = mean_of(lengths);
    *stance[s] = mean_of(stances);
    *peak[s] = mean_of(peaks);
    all_times.insert(all_times.end(), times.begin(), times.end());
    all_lengths.insert(all_lengths.end(), lengths.begin(), lengths.end());
  }
  g.stride_time = mean_of(all_times);
  g.stride_length = mean_of(all_lengths);
  g.cadence = 120.0 / g.stride_time;

  /* range of motion and cycle profiles */
  const RowMatrix right = extract_features(t, {{"q", "pelvis_tilt"},
                                               {"q", "hip_flexion_r"},
                                               {"q", "knee_angle_r"},
                                               {"q", "ankle_angle_r"}});
  const RowMatrix left =
      extract_features(t, {{"q", "hip_flexion_l"}, {"q", "knee_angle_l"}, {"q", "ankle_angle_l"}});
  const Eigen::RowVectorXd rom_r = mean_rom(t.time, right, ev.strides_r, o.cycle_points);
  const Eigen::RowVectorXd rom_l = mean_rom(t.time, left, ev.strides_l, o.cycle_points);
  g.rom = {rom_r[0], rom_r[1], rom_r[2], rom_r[3], rom_l[0], rom_l[1], rom_l[2]};

  GaitSymmetry& y = g.symmetry;
  y.stride_time_si = symmetry_index(g.stride_time_r, g.stride_time_l);
  y.stance_si = symmetry_index(g.stance_r, g.stance_l);
  y.peak_grf_si = symmetry_index(g.peak_grf_r, g.peak_grf_l);
  y.rom_hip_si = symmetry_index(g.rom.hip_flexion_r, g.rom.hip_flexion_l);
  y.rom_knee_si = symmetry_index(g.rom.knee_angle_r, g.rom.knee_angle_l);
  y.rom_ankle_si = symmetry_index(g.rom.ankle_angle_r, g.rom.ankle_angle_l);
  if (!ev.strides_r.empty() && !ev.strides_l.empty()) {
    const RowMatrix pr = mean_cycle(t.time, right.rightCols(3), ev.strides_r, o.cycle_points);
    const RowMatrix pl = mean_cycle(t.time, left, ev.strides_l, o.cycle_points);
    const Eigen::RowVectorXd rms = ((pr - pl).array().square().colwise().mean()).sqrt();
    y.profile_rms_hip = rms[0], y.profile_rms_knee = rms[1], y.profile_rms_ankle = rms[2];
  } else {
    y.profile_rms_hip = y.profile_rms_knee = y.profile_rms_ankle = kNaN;
  }
  return g;
}

std::vector<NamedValue> GaitMetrics::named() const {
  const GaitSymmetry& y = symmetry;
  return {{"strides_r", "1", static_cast<double>(strides_r)},
          {"strides_l", "1", static_cast<double>(strides_l)},
          {"walking_speed", "m/s", walking_speed},
          {"stride_time", "s", stride_time},
          {"stride_time_r", "s", stride_time_r},
          {"stride_time_l", "s", stride_time_l},
          {"stride_length", "m", stride_length},
          {"stride_length_r", "m", stride_length_r},
          {"stride_length_l", "m", stride_length_l},
          {"cadence", "steps/min", cadence},
          {"stance_r", "%", stance_r},
          {"stance_l", "%", stance_l},
          {"cost_of_transport", "J/(kg m)", cost_of_transport},
          {"peak_grf_r", "BW", peak_grf_r},
          {"peak_grf_l", "BW", peak_grf_l},
          {"rom_pelvis_tilt", "rad", rom.pelvis_tilt},
          {"rom_hip_flexion_r", "rad", rom.hip_flexion_r},
          {"rom_knee_angle_r", "rad", rom.knee_angle_r},
          {"rom_ankle_angle_r", "rad", rom.ankle_angle_r},
          {"rom_hip_flexion_l", "rad", rom.hip_flexion_l},
          {"rom_knee_angle_l", "rad", rom.knee_angle_l},
          {"rom_ankle_angle_l", "rad", rom.ankle_angle_l},
          {"symmetry_stride_time_si", "%", y.stride_time_si},
          {"symmetry_stance_si", "%", y.stance_si},
          {"symmetry_peak_grf_si", "%", y.peak_grf_si},
          {"symmetry_rom_hip_si", "%", y.rom_hip_si},
          {"symmetry_rom_knee_si", "%", y.rom_knee_si},
          {"symmetry_rom_ankle_si", "%", y.rom_ankle_si},
          {"symmetry_profile_rms_hip", "rad", y.profile_rms_hip},
          {"symmetry_profile_rms_knee", "rad", y.profile_rms_knee},
          {"symmetry_profile_rms_ankle", "rad", y.profile_rms_ankle}};
}

ConditionGait compute_condition_gait(const std::vector<Trajectory>& rollouts,
                                     const GaitOptions& o) {
  ConditionGait out;
  std::vector<std::vector<NamedValue>> rows;
  for (const auto& t : rollouts) {
    out.rollouts.push_back(compute_gait_metrics(t, o));
    rows.push_back(out.rollouts.back().named());
  }
  out.summary = summarise(rows);
  return out;
}

CycleProfile compute_cycle_profile(const std::vector<Trajectory>& rollouts,
                                   const std::vector<Feature>& features, const std::string& leg,
                                   const GaitOptions& o) {
  if (auto e = o.validate()) throw InputError("gait options", *e);
  if (leg != "r" && leg != "l")
    throw InputError("cycle profile", "expected leg \"r\" or \"l\", got \"" + leg + "\"");
  CycleProfile p;
  p.features = features;
  p.percent = Eigen::VectorXd::LinSpaced(o.cycle_points, 0.0, 100.0);
  std::vector<RowMatrix> per_rollout;
  for (const auto& t : rollouts) {
    if (auto e = validate(t)) throw InputError("rollout", *e);
    if (t.samples() < 2) continue;
    const GaitEvents ev =
        compute_gait_events(t, o.body_mass * o.gravity, o.events, t.time[0] + o.skip_initial);
    const std::vector<Stride>& strides = leg == "r" ? ev.strides_r : ev.strides_l;
    if (strides.empty()) continue;
    per_rollout.push_back(
        mean_cycle(t.time, extract_features(t, features), strides, o.cycle_points));
  }
  const Eigen::Index f = static_cast<Eigen::Index>(features.size());
  p.rollouts = static_cast<int>(per_rollout.size());
  p.mean = RowMatrix::Zero(o.cycle_points, f);
  p.sd = RowMatrix::Zero(o.cycle_points, f);
  if (per_rollout.empty()) {
    p.mean.setConstant(kNaN), p.sd.setConstant(kNaN);
    return p;
  }
  for (const auto& m : per_rollout) p.mean += m;
  p.mean /= static_cast<double>(per_rollout.size());
  if (per_rollout.size() > 1) {
    for (const auto& m : per_rollout) p.sd += (m - p.mean).array().square().matrix();
    p.sd = (p.sd / static_cast<double>(per_rollout.size() - 1)).cwiseSqrt();
  }
  return p;
}

}  // namespace exo::metrics
