#include "gait/measures.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace exo::gait {
namespace {

double norm3(const Series& s, std::size_t r) {
  const double x = s.at(r, 0), y = s.at(r, 1), z = s.at(r, 2);
  return std::sqrt(x * x + y * y + z * z);
}

std::size_t column_of(const Series& s, const std::string& name) {
  const int c = s.find_column(name);
  EXO_DEMAND(c >= 0, "no column " + name + " in " + s.name);
  return static_cast<std::size_t>(c);
}

/* SCONE GaitMeasure::GetGaitDist: the mean of the two smallest of COM x and the feet's x */
double gait_distance(const Trajectory& t, std::size_t r) {
  std::array<double, 3> x = {t.com_position.at(r, 0), t.foot_position.at(r, 0),
                             t.foot_position.at(r, 1)};
  std::sort(x.begin(), x.end());
  return 0.5 * (x[0] + x[1]);
}

}  // namespace

double apply_threshold(double m, double threshold, double transition) {
  if (m < threshold) return 0.0;
  if (m < threshold + transition) return m * (m - threshold) / transition;
  return m;
}

GaitMeasureResult compute_gait_measure(const Trajectory& t, double body_weight, double max_duration,
                                       const GaitMeasureOptions& o) {
  GaitMeasureResult res;
  const std::size_t n = t.rows();
  if (n == 0) return res;
  double weighted = 0, sum_dt = 0;
  double prev_time = 0, prev_dist = 0, last_step = -1e300;
  std::array<bool, 2> loaded = {norm3(t.grf_r, 0) / body_weight >= o.load_threshold,
                                norm3(t.grf_l, 0) / body_weight >= o.load_threshold};
  for (std::size_t r = 1; r < n; ++r) {
    bool new_contact = false;
    for (int leg = 0; leg < 2; ++leg) {
      const bool now = norm3(leg == 0 ? t.grf_r : t.grf_l, r) / body_weight >= o.load_threshold;
      if (now && !loaded[leg]) new_contact = true;
      loaded[leg] = now;
    }
    const double time = t.time.at(r, 0);
    if (!new_contact || time - last_step < o.min_step_duration) continue;
    last_step = time;
    ++res.steps;
    const double dist = gait_distance(t, r);
    if (res.steps > o.initiation_steps) {
      const double dt = time - prev_time;
      if (dt > 0) {
        const double v = (dist - prev_dist) / dt;
        const double p = v < o.min_velocity ? v - o.min_velocity
                                            : (v > o.max_velocity ? v - o.max_velocity : 0.0);
        const double norm =
            std::clamp(1.0 - std::abs(p) / std::max(o.min_velocity, 0.1), -1.0, 1.0);
        weighted += dt * norm;
        sum_dt += dt;
      }
    }
    prev_time = time;
    prev_dist = dist;
  }
  res.measured_time = sum_dt;
  const double end = t.time.at(n - 1, 0);
  const double lost = std::max(0.0, max_duration - end);
  const double denom = sum_dt + lost;
  res.result = denom > 0 ? 1.0 - weighted / denom : 1.0;
  return res;
}

double compute_cost_of_transport(const Trajectory& t, double mass) {
  EXO_DEMAND(mass > 0, "mass > 0");
  const std::size_t n = t.rows();
  if (n < 2) return 0.0;
  double energy = 0;
  for (std::size_t r = 1; r < n; ++r)
    energy += 0.5 * (t.metabolic_power.at(r, 0) + t.metabolic_power.at(r - 1, 0)) *
              (t.time.at(r, 0) - t.time.at(r - 1, 0));
  const double dx = std::abs(t.com_position.at(n - 1, 0) - t.com_position.at(0, 0));
  return energy / (mass * std::max(1.0, dx));
}

double compute_dof_range_penalty(const Trajectory& t, const std::string& coordinate, double min_deg,
                                 double max_deg) {
  const std::size_t c = column_of(t.q, coordinate);
  const std::size_t n = t.rows();
  if (n == 0) return 0.0;
  double sum = 0;
  for (std::size_t r = 0; r < n; ++r) {
    const double deg = t.q.at(r, c) * 180.0 / M_PI;
    const double v = deg < min_deg ? min_deg - deg : (deg > max_deg ? deg - max_deg : 0.0);
    sum += v * v;
  }
  return sum / static_cast<double>(n);
}

double compute_limit_torque_penalty(const Trajectory& t, const std::string& coordinate) {
  const std::size_t c = column_of(t.limit_torque, coordinate);
  const std::size_t n = t.rows();
  if (n == 0) return 0.0;
  double sum = 0;
  for (std::size_t r = 0; r < n; ++r) sum += std::abs(t.limit_torque.at(r, c));
  return sum / static_cast<double>(n);
}

double compute_grf_penalty(const Trajectory& t, double body_weight, double max_bw,
                           double start_time) {
  EXO_DEMAND(body_weight > 0, "body weight > 0");
  double sum = 0;
  std::size_t count = 0;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    if (t.time.at(r, 0) < start_time) continue;
    sum += std::max(0.0, (norm3(t.grf_r, r) + norm3(t.grf_l, r)) / body_weight - max_bw);
    ++count;
  }
  return count ? sum / static_cast<double>(count) : 0.0;
}

double compute_average_speed(const Trajectory& t, double start_time) {
  const std::size_t n = t.rows();
  std::size_t first = 0;
  while (first < n && t.time.at(first, 0) < start_time) ++first;
  if (n < 2 || first >= n - 1) return 0.0;
  const double dt = t.time.at(n - 1, 0) - t.time.at(first, 0);
  return dt > 0 ? (t.com_position.at(n - 1, 0) - t.com_position.at(first, 0)) / dt : 0.0;
}

std::vector<double> compute_mean_cycle(const Trajectory& t, const std::string& column,
                                       double body_weight, double start_time, std::size_t points,
                                       double load_threshold) {
  EXO_DEMAND(points >= 2 && body_weight > 0, "cycle profile options");
  const std::size_t c = column_of(t.q, column);
  std::vector<std::size_t> strikes;
  for (std::size_t r = 1; r < t.rows(); ++r) {
    const bool before = norm3(t.grf_r, r - 1) / body_weight >= load_threshold;
    const bool now = norm3(t.grf_r, r) / body_weight >= load_threshold;
    if (now && !before && t.time.at(r, 0) >= start_time) strikes.push_back(r);
  }
  std::vector<double> mean;
  if (strikes.size() < 2) return mean;
  mean.assign(points, 0.0);
  for (std::size_t k = 0; k + 1 < strikes.size(); ++k) {
    const double t0 = t.time.at(strikes[k], 0), t1 = t.time.at(strikes[k + 1], 0);
    std::size_t r = strikes[k];
    for (std::size_t i = 0; i < points; ++i) {
      const double ti = t0 + (t1 - t0) * static_cast<double>(i) / static_cast<double>(points - 1);
      while (r + 1 < strikes[k + 1] && t.time.at(r + 1, 0) <= ti) ++r;
      const double ta = t.time.at(r, 0), tb = t.time.at(r + 1, 0);
      const double w = tb > ta ? (ti - ta) / (tb - ta) : 0.0;
      mean[i] += (1 - w) * t.q.at(r, c) + w * t.q.at(r + 1, c);
    }
  }
  for (double& v : mean) v /= static_cast<double>(strikes.size() - 1);
  return mean;
}

double compute_rmse(const std::vector<double>& a, const std::vector<double>& b) {
  EXO_DEMAND(a.size() == b.size() && !a.empty(), "rmse of equally long profiles");
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s / static_cast<double>(a.size()));
}

std::vector<double> ObjectiveTerms::residuals() const {
  return {std::sqrt(gait), std::sqrt(effort), std::sqrt(ankle),
          std::sqrt(knee), std::sqrt(grf),    speed_residual};
}

std::vector<std::string> objective_term_names() {
  return {"gait", "effort", "ankle", "knee", "grf", "speed"};
}

ObjectiveTerms compute_objective(const Trajectory& t, double mass, double body_weight,
                                 const ObjectiveOptions& o) {
  ObjectiveTerms m;
  m.raw_gait = compute_gait_measure(t, body_weight, o.max_duration, o.gait).result;
  m.gait = o.gait_weight * apply_threshold(m.raw_gait, o.gait_threshold, 0.0);
  m.cost_of_transport = compute_cost_of_transport(t, mass);
  m.effort = o.effort_weight * m.cost_of_transport;
  for (const char* side : {"_r", "_l"}) {
    m.ankle += o.ankle_weight * compute_dof_range_penalty(t, std::string("ankle_angle") + side,
                                                          o.ankle_min_deg, o.ankle_max_deg);
    m.knee += o.knee_weight *
              apply_threshold(compute_limit_torque_penalty(t, std::string("knee_angle") + side),
                              o.knee_threshold, 0.0);
  }
  m.grf = o.grf_weight * compute_grf_penalty(t, body_weight, o.grf_max_bw, o.grf_start_time);
  m.average_speed = compute_average_speed(t, o.speed_start_time);
  if (o.target_speed > 0) {
    const double e = m.average_speed - o.target_speed;
    m.speed = o.speed_weight * e * e;
    m.speed_residual = std::sqrt(o.speed_weight) * e;
  }
  m.total = m.gait + m.effort + m.ankle + m.knee + m.grf + m.speed;
  return m;
}

}  // namespace exo::gait
