#include "rl/toy_envs.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/rng.h"

namespace exo::rl {

std::optional<std::string> PointMassOptions::validate() const {
  if (!(dt > 0)) return "point mass: expected dt > 0, got " + std::to_string(dt);
  if (horizon < 1) return "point mass: expected horizon ≥ 1, got " + std::to_string(horizon);
  if (!(bound > start_range)) return "point mass: expected bound > start_range";
  if (!(force_gain > 0) || !(damping >= 0)) return "point mass: expected force_gain > 0 and damping ≥ 0";
  return std::nullopt;
}

PointMassEnv::PointMassEnv(const PointMassOptions& options) : o_(options) {
  const auto err = options.validate();
  EXO_DEMAND(!err, err.value_or(""));
}

std::vector<double> PointMassEnv::reset(std::uint64_t seed) {
  Rng rng(seed);
  s_ = {rng.uniform(-o_.start_range, o_.start_range), rng.uniform(-o_.start_range, o_.start_range), 0.0, 0.0};
  t_ = 0;
  return observation();
}

StepResult PointMassEnv::step(std::span<const double> action) {
  EXO_DEMAND(action.size() == 2, "point mass: expected a 2-D action");
  const double ax = std::clamp(action[0], -1.0, 1.0), ay = std::clamp(action[1], -1.0, 1.0);
  /* semi-implicit Euler of p'' = k a − c p' */
  s_[2] += o_.dt * (o_.force_gain * ax - o_.damping * s_[2]);
  s_[3] += o_.dt * (o_.force_gain * ay - o_.damping * s_[3]);
  s_[0] += o_.dt * s_[2];
  s_[1] += o_.dt * s_[3];
  ++t_;
  StepResult r;
  r.observation = observation();
  const double dist = std::hypot(s_[0] - o_.goal[0], s_[1] - o_.goal[1]);
  const double effort = ax * ax + ay * ay;
  r.terminated = std::max(std::abs(s_[0]), std::abs(s_[1])) > o_.bound;
  r.truncated = !r.terminated && t_ >= o_.horizon;
  const double crash = r.terminated ? -static_cast<double>(o_.horizon - t_ + 1) : 0.0;
  r.info.reward_terms = {-dist, -effort, crash};
  r.reward = -dist - o_.effort_weight * effort + crash;
  return r;
}

std::optional<std::vector<double>> PointMassEnv::snapshot_state() const {
  return std::vector<double>{s_[0], s_[1], s_[2], s_[3], static_cast<double>(t_)};
}

void PointMassEnv::restore_state(std::span<const double> state) {
  EXO_DEMAND(state.size() == 5, "point mass: expected a 5-number state");
  s_ = {state[0], state[1], state[2], state[3]};
  t_ = static_cast<int>(state[4]);
}

std::array<double, 2> PointMassEnv::pd_action(const std::vector<double>& obs, const std::array<double, 2>& target) {
  constexpr double kp = 2.0, kd = 1.5;
  return {std::clamp(kp * (target[0] - obs[0]) - kd * obs[2], -1.0, 1.0),
          std::clamp(kp * (target[1] - obs[1]) - kd * obs[3], -1.0, 1.0)};
}

}  // namespace exo::rl
