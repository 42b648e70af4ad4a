#include "gait/measures.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace exo::gait {
namespace {

/* rows and columns as the loops below count them */
std::size_t rows(const Trajectory& t) { return static_cast<std::size_t>(t.samples()); }
double at(const Block& b, std::size_t r, std::size_t c) {
  EXO_DEMAND(r < static_cast<std::size_t>(b.values.rows()) && c < static_cast<std::size_t>(b.values.cols()),
             "trajectory index out of range");
  return b.values(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c));
}
double time_at(const Trajectory& t, std::size_t r) { return t.time[static_cast<Eigen::Index>(r)]; }

double norm3(const Block& s, std::size_t r) {
  const double x = at(s, r, 0), y = at(s, r, 1), z = at(s, r, 2);
  return std::sqrt(x * x + y * y + z * z);
}

std::size_t column_of(const Block& s, const std::string& name) {
  const int c = s.find_column(name);
  EXO_DEMAND(c >= 0, "no column " + name);
  return static_cast<std::size_t>(c);
}

/* SCONE GaitMeasure::GetGaitDist: the mean of the two smallest of COM x and the feet's x */
double gait_distance(const Trajectory& t, std::size_t r) {
  std::array<double, 3> x = {at(t.com_position, r, 0), at(t.foot_position, r, 0),
                             at(t.foot_position, r, 1)};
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
  const std::size_t n = rows(t);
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
    const double time = time_at(t, r);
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
  const double end = time_at(t, n - 1);
  const double lost = std::max(0.0, max_duration - end);
  const double denom = sum_dt + lost;
  res.result = denom > 0 ? 1.0 - weighted / denom : 1.0;
  return res;
}

double compute_cost_of_transport(const Trajectory& t, double mass) {
  EXO_DEMAND(mass > 0, "mass > 0");
  const std::size_t n = rows(t);
  if (n < 2) return 0.0;
  double energy = 0;
  for (std::size_t r = 1; r < n; ++r)
    energy += 0.5 * (at(t.metabolic_power, r, 0) + at(t.metabolic_power, r - 1, 0)) *
              (time_at(t, r) - time_at(t, r - 1));
  const double dx = std::abs(at(t.com_position, n - 1, 0) - at(t.com_position, 0, 0));
  return energy / (mass * std::max(1.0, dx));
}

double compute_dof_range_penalty(const Trajectory& t, const std::string& coordinate, double min_deg,
                                 double max_deg) {
  const std::size_t c = column_of(t.q, coordinate);
  const std::size_t n = rows(t);
  if (n == 0) return 0.0;
  double sum = 0;
  for (std::size_t r = 0; r < n; ++r) {
    const double deg = at(t.q, r, c) * 180.0 / M_PI;
    const double v = deg < min_deg ? min_deg - deg : (deg > max_deg ? deg - max_deg : 0.0);
    sum += v * v;
  }
  return sum / static_cast<double>(n);
}

double compute_limit_torque_penalty(const Trajectory& t, const std::string& coordinate) {
  const std::size_t c = column_of(t.limit_torque, coordinate);
  const std::size_t n = rows(t);
  if (n == 0) return 0.0;
  double sum = 0;
  for (std::size_t r = 0; r < n; ++r) sum += std::abs(at(t.limit_torque, r, c));
  return sum / static_cast<double>(n);
}

double compute_grf_penalty(const Trajectory& t, double body_weight, double max_bw,
                           double start_time) {
  EXO_DEMAND(body_weight > 0, "body weight > 0");
  double sum = 0;
  std::size_t count = 0;
  for (std::size_t r = 0; r < rows(t); ++r) {
    if (time_at(t, r) < start_time) continue;
    sum += std::max(0.0, (norm3(t.grf_r, r) + norm3(t.grf_l, r)) / body_weight - max_bw);
    ++count;
  }
  return count ? sum / static_cast<double>(count) : 0.0;
}

double compute_average_speed(const Trajectory& t, double start_time) {
  const std::size_t n = rows(t);
  std::size_t first = 0;
  while (first < n && time_at(t, first) < start_time) ++first;
  if (n < 2 || first >= n - 1) return 0.0;
  const double dt = time_at(t, n - 1) - time_at(t, first);
  return dt > 0 ? (at(t.com_position, n - 1, 0) - at(t.com_position, first, 0)) / dt : 0.0;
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
