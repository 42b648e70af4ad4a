#include "study/pd_tracking.h"

#include <cmath>
#include <sstream>
#include <string>

#include "core/error.h"

namespace exo::study {

namespace {

control::LegCycle leg_cycle(const std::vector<Trajectory>& healthy, const metrics::GaitOptions& o,
                            const std::string& leg) {
  const std::string hip = "hip_flexion_" + leg, knee = "knee_angle_" + leg;
  const std::vector<metrics::Feature> features = {{"q", hip}, {"q", knee}, {"qdot", hip}, {"qdot", knee}};
  const metrics::CycleProfile p = metrics::compute_cycle_profile(healthy, features, leg, o);
  if (p.rollouts == 0)
    throw InputError("healthy rollouts", "no stride of the " + std::string(leg == "r" ? "right" : "left") +
                                             " leg: no reference cycle for pd_tracking");
  control::LegCycle c;
  for (Eigen::Index i = 0; i + 1 < p.mean.rows(); ++i) { /* 0 % … 99 %: 100 % is 0 % again */
    c.q.push_back({p.mean(i, 0), p.mean(i, 1)});
    c.qdot.push_back({p.mean(i, 2), p.mean(i, 3)});
  }
  return c;
}

}  // namespace

control::ReferenceCycle healthy_reference_cycle(const std::vector<Trajectory>& healthy,
                                                const metrics::GaitOptions& options) {
  control::ReferenceCycle r;
  r.right = leg_cycle(healthy, options, "r");
  r.left = leg_cycle(healthy, options, "l");
  const metrics::ConditionGait g = metrics::compute_condition_gait(healthy, options);
  for (const metrics::NamedStat& s : g.summary)
    if (s.name == "stride_time") r.stride_time = s.stat.mean;
  if (!(std::isfinite(r.stride_time) && r.stride_time > 0))
    throw InputError("healthy rollouts", "no stride time: no reference cycle for pd_tracking");
  return r;
}

namespace {

constexpr const char* kLegs[] = {"right", "left"};
constexpr const char* kGainNames[] = {"kp_hip", "kd_hip", "kp_knee", "kd_knee"};

std::array<double*, 4> gain_fields(control::PdGains& g) { return {&g.kp_hip, &g.kd_hip, &g.kp_knee, &g.kd_knee}; }

void write_pairs(io::H5Writer& w, const std::string& path, const std::vector<std::array<double, 2>>& v,
                 const char* units) {
  std::vector<double> flat;
  for (const auto& p : v) flat.insert(flat.end(), p.begin(), p.end());
  w.write_matrix(path, v.size(), 2, flat.data(), units, {"hip", "knee"});
}

std::vector<std::array<double, 2>> read_pairs(const io::H5Reader& r, const std::string& path, std::size_t points) {
  if (!r.exists(path)) throw InputError(r.path(), "no dataset " + path);
  const io::Matrix m = r.read_matrix(path);
  if (m.cols != 2 || m.rows < 2 || (points && m.rows != points))
    throw InputError(r.path(), path + ": expected " + (points ? std::to_string(points) : std::string(">= 2")) +
                                   " rows × 2 (hip, knee), got " + std::to_string(m.rows) + " × " +
                                   std::to_string(m.cols));
  std::vector<std::array<double, 2>> v(m.rows);
  for (std::size_t i = 0; i < m.rows; ++i) {
    v[i] = {m.at(i, 0), m.at(i, 1)};
    if (!std::isfinite(v[i][0]) || !std::isfinite(v[i][1]))
      throw InputError(r.path(), path + ": a non-finite value in row " + std::to_string(i));
  }
  return v;
}

}  // namespace

void save_pd_tracking(const std::string& path, const PdTracking& pd, const io::Provenance& provenance) {
  io::H5Writer w(path);
  w.set_provenance(provenance);
  write_pd_tracking(w, pd);
  w.commit();
}

void write_pd_tracking(io::H5Writer& w, const PdTracking& pd) {
  for (int leg = 0; leg < 2; ++leg) {
    const control::LegCycle& c = leg == 0 ? pd.reference.right : pd.reference.left;
    write_pairs(w, std::string("/reference/") + kLegs[leg] + "_q", c.q, "rad");
    write_pairs(w, std::string("/reference/") + kLegs[leg] + "_qdot", c.qdot, "rad/s");
  }
  w.set_attribute("/reference", "stride_time", pd.reference.stride_time);
  control::PdGains g = pd.gains;
  const std::array<double*, 4> f = gain_fields(g);
  for (int i = 0; i < 4; ++i) w.set_attribute("/gains", kGainNames[i], *f[i]);
  w.set_attribute("/gains", "units", std::string_view("N·m/rad (kp), N·m·s/rad (kd)"));
  std::string seeds;
  for (std::uint64_t s : pd.tuning_seeds) seeds += std::to_string(s) + "\n";
  w.set_attribute("/", "tuning_seeds", std::string_view(seeds));
}

PdTracking load_pd_tracking(const std::string& path) {
  const io::H5Reader r(path);
  PdTracking pd;
  for (int leg = 0; leg < 2; ++leg) {
    control::LegCycle& c = leg == 0 ? pd.reference.right : pd.reference.left;
    c.q = read_pairs(r, std::string("/reference/") + kLegs[leg] + "_q", 0);
    c.qdot = read_pairs(r, std::string("/reference/") + kLegs[leg] + "_qdot", c.q.size());
  }
  pd.reference.stride_time = r.read_double_attribute("/reference", "stride_time");
  if (!(std::isfinite(pd.reference.stride_time) && pd.reference.stride_time > 0))
    throw InputError(path, "/reference stride_time: expected > 0, got " + std::to_string(pd.reference.stride_time));
  const std::array<double*, 4> f = gain_fields(pd.gains);
  for (int i = 0; i < 4; ++i) {
    *f[i] = r.read_double_attribute("/gains", kGainNames[i]);
    if (!(std::isfinite(*f[i]) && *f[i] >= 0))
      throw InputError(path, std::string("/gains ") + kGainNames[i] + ": expected a finite value >= 0, got " +
                                 std::to_string(*f[i]));
  }
  std::istringstream in(r.read_string_attribute("/", "tuning_seeds"));
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) {
      if (line.find_first_not_of("0123456789") != std::string::npos || line.size() > 20)
        throw InputError(path, "tuning_seeds: expected one decimal seed per line, got \"" + line + "\"");
      pd.tuning_seeds.push_back(std::stoull(line));
    }
  return pd;
}

}  // namespace exo::study
