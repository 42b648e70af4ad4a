#include "metrics/gait_events.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "core/error.h"

namespace exo::metrics {

std::optional<std::string> GaitEventOptions::validate() const {
  if (!(on_threshold_bw > 0 && on_threshold_bw < 1))
    return "on_threshold_bw: expected a fraction in (0, 1), got " + std::to_string(on_threshold_bw);
  if (!(off_threshold_bw >= 0 && off_threshold_bw < on_threshold_bw))
    return "off_threshold_bw: expected 0 <= value < on_threshold_bw, got " +
           std::to_string(off_threshold_bw);
  if (!(min_stride_time > 0 && max_stride_time > min_stride_time))
    return "min_stride_time, max_stride_time: expected 0 < min < max, got " +
           std::to_string(min_stride_time) + ", " + std::to_string(max_stride_time);
  if (!(min_contact_time >= 0 && min_swing_time >= 0))
    return "min_contact_time, min_swing_time: expected times >= 0 s, got " +
           std::to_string(min_contact_time) + ", " + std::to_string(min_swing_time);
  return std::nullopt;
}

namespace {

/* time at which the segment (t0, f0)–(t1, f1) reaches level */
double crossing(double t0, double f0, double t1, double f1, double level) {
  if (f1 == f0) return t1;
  const double s = (level - f0) / (f1 - f0);
  return t0 + std::clamp(s, 0.0, 1.0) * (t1 - t0);
}

}  // namespace

FootEvents detect_foot_events(const Eigen::VectorXd& time, const Eigen::VectorXd& f, double on,
                              double off, double min_contact, double min_swing) {
  EXO_DEMAND(time.size() == f.size(), "time and force lengths differ");
  EXO_DEMAND(off >= 0 && off < on, "thresholds need 0 <= off < on");
  EXO_DEMAND(min_contact >= 0 && min_swing >= 0, "debouncing times must be >= 0");
  constexpr double kInf = std::numeric_limits<double>::infinity();
  /* contacts as [start, end) intervals; -inf: loaded at the first sample, +inf: still loaded */
  std::vector<std::pair<double, double>> contacts;
  if (time.size() == 0) return {};
  bool contact = f[0] >= on;
  if (contact) contacts.emplace_back(-kInf, kInf);
  for (Eigen::Index k = 1; k < time.size(); ++k) {
    if (!contact && f[k] >= on) {
      contact = true;
      contacts.emplace_back(crossing(time[k - 1], f[k - 1], time[k], f[k], on), kInf);
    } else if (contact && f[k] < off) {
      contact = false;
      contacts.back().second = crossing(time[k - 1], f[k - 1], time[k], f[k], off);
    }
  }
  /* join contacts separated by a short flight, then drop short contacts */
  std::vector<std::pair<double, double>> joined;
  for (const auto& c : contacts) {
    if (!joined.empty() && c.first - joined.back().second < min_swing) {
      joined.back().second = c.second;
    } else {
      joined.push_back(c);
    }
  }
  FootEvents ev;
  for (const auto& [start, end] : joined) {
    if (end - start < min_contact) continue;
    if (std::isfinite(start)) ev.heel_strikes.push_back(start);
    if (std::isfinite(end)) ev.toe_offs.push_back(end);
  }
  return ev;
}

std::vector<Stride> make_strides(const FootEvents& ev, const GaitEventOptions& o, double t_from) {
  std::vector<Stride> out;
  std::size_t to = 0;
  for (std::size_t i = 0; i + 1 < ev.heel_strikes.size(); ++i) {
    Stride s;
    s.start = ev.heel_strikes[i];
    s.end = ev.heel_strikes[i + 1];
    if (s.start < t_from || s.duration() < o.min_stride_time || s.duration() > o.max_stride_time)
      continue;
    while (to < ev.toe_offs.size() && ev.toe_offs[to] <= s.start) ++to;
    if (to < ev.toe_offs.size() && ev.toe_offs[to] < s.end) s.toe_off = ev.toe_offs[to];
    out.push_back(s);
  }
  return out;
}

GaitEvents compute_gait_events(const Trajectory& t, double body_weight, const GaitEventOptions& o,
                               double t_from) {
  if (auto e = o.validate()) throw InputError("gait events", *e);
  EXO_DEMAND(body_weight > 0, "body weight must be > 0");
  GaitEvents g;
  const Block* blocks[2] = {&t.grf_r, &t.grf_l};
  const char* names[2] = {"grf_r", "grf_l"};
  FootEvents* feet[2] = {&g.right, &g.left};
  for (int s = 0; s < 2; ++s) {
    if (blocks[s]->empty())
      throw InputError(names[s], "expected a recorded ground reaction force, got none");
    const int c = blocks[s]->column(names[s], o.vertical_column);
    const Eigen::VectorXd fy = blocks[s]->values.col(c);
    *feet[s] =
        detect_foot_events(t.time, fy, o.on_threshold_bw * body_weight,
                           o.off_threshold_bw * body_weight, o.min_contact_time, o.min_swing_time);
  }
  g.strides_r = make_strides(g.right, o, t_from);
  g.strides_l = make_strides(g.left, o, t_from);
  return g;
}

void interpolate_rows(const Eigen::VectorXd& time, const RowMatrix& x, const Eigen::VectorXd& at,
                      RowMatrix& out) {
  EXO_DEMAND(time.size() == x.rows() && time.size() > 0,
             "interpolate_rows: time and rows differ or are empty");
  out.resize(at.size(), x.cols());
  const Eigen::Index n = time.size();
  Eigen::Index k = 0;  // time[k] <= at[i] < time[k + 1] (monotone walk)
  for (Eigen::Index i = 0; i < at.size(); ++i) {
    const double s = at[i];
    if (s <= time[0]) {
      out.row(i) = x.row(0);
      continue;
    }
    if (s >= time[n - 1]) {
      out.row(i) = x.row(n - 1);
      continue;
    }
    if (i > 0 && s < at[i - 1]) k = 0;  // not ascending: restart the walk
    while (k + 1 < n && time[k + 1] <= s) ++k;
    const double w = (s - time[k]) / (time[k + 1] - time[k]);
    out.row(i) = (1 - w) * x.row(k) + w * x.row(k + 1);
  }
}

Eigen::VectorXd cycle_instants(const Stride& stride, int points) {
  EXO_DEMAND(points >= 2, "a cycle needs >= 2 points");
  return Eigen::VectorXd::LinSpaced(points, stride.start, stride.end);
}

}  // namespace exo::metrics
