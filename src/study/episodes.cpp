#include "study/episodes.h"

#include <cmath>

#include "core/error.h"
#include "env/exo_env.h"
#include "sim/sim.h"

namespace exo::study {

io::StoTable make_sto(const model::ModelSpec& spec, const Trajectory& t, const std::string& name) {
  io::StoTable s;
  s.name = name;
  auto joint_of = [&](const std::string& c) {
    for (const model::Coordinate& k : spec.coordinates)
      if (k.name == c) return k.joint;
    return std::string("unknown");
  };
  for (const char* c : sim::kCoordinateNames) s.columns.push_back("/jointset/" + joint_of(c) + "/" + c + "/value");
  for (const char* c : sim::kCoordinateNames) s.columns.push_back("/jointset/" + joint_of(c) + "/" + c + "/speed");
  for (const std::string& m : t.activation.columns) s.columns.push_back("/forceset/" + m + "/activation");
  s.time.assign(t.time.data(), t.time.data() + t.samples());
  for (Eigen::Index r = 0; r < t.samples(); ++r)
    for (const Block* b : {&t.q, &t.qdot, &t.activation})
      for (Eigen::Index c = 0; c < b->values.cols(); ++c) s.values.push_back(b->values(r, c));
  return s;
}

rl::ExpertData make_expert_data(const std::vector<Trajectory>& episodes, double policy_period,
                                const std::string& file) {
  long n = 0;
  for (const Trajectory& t : episodes) {
    if (t.samples() < 2) throw InputError(file, "an expert episode has fewer than 2 samples");
    const double dt = t.time[1] - t.time[0];
    if (std::abs(dt - policy_period) > 1e-9)
      throw InputError(file, "expert samples every " + std::to_string(dt) + " s, the policy acts every " +
                                 std::to_string(policy_period) + " s");
    if (t.q.values.cols() != 9 || t.qdot.values.cols() != 9) throw InputError(file, "expert q/qdot need 9 columns");
    n += t.samples() - 1;
  }
  if (n == 0) throw InputError(file, "no expert episodes");
  rl::ExpertData d;
  d.observations.resize(sim::kNumObs, n);
  d.next_observations.resize(sim::kNumObs, n);
  long c = 0;
  for (const Trajectory& t : episodes)
    for (Eigen::Index r = 0; r + 1 < t.samples(); ++r, ++c) {
      const auto a = env::expert_observation(&t.q.values(r, 0), &t.qdot.values(r, 0));
      const auto b = env::expert_observation(&t.q.values(r + 1, 0), &t.qdot.values(r + 1, 0));
      for (int i = 0; i < sim::kNumObs; ++i) {
        d.observations(i, c) = a[i];
        d.next_observations(i, c) = b[i];
      }
    }
  return d;
}

}  // namespace exo::study
