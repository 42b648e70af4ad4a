// Small deterministic control tasks on which the learning machinery is proven (tests, benchmarks).
#pragma once

#include <array>
#include <optional>
#include <string>

#include "rl/env.h"

namespace exo::rl {

/// A 2-D point mass (double integrator) pushed by a bounded force towards a goal.
struct PointMassOptions {
  std::array<double, 2> goal{0.0, 0.0};  ///< goal position [m].
  double dt = 0.1;                       ///< control step [s].
  double force_gain = 1.0;               ///< acceleration per unit action [m/s²].
  double damping = 0.5;                  ///< linear velocity damping [1/s].
  double start_range = 1.0;              ///< initial position ~ U(−r, r)² [m], initial velocity 0.
  int horizon = 50;                      ///< steps before truncation.
  double bound = 3.0;                    ///< leaving |p|∞ > bound terminates the episode [m].
  double effort_weight = 0.05;           ///< weight of the effort term in the env's own reward.

  /// An error message when the options are unusable, else nothing.
  std::optional<std::string> validate() const;
};

/// Observation (x, y, vx, vy); action (fx, fy) clipped to [−1, 1]; reward terms "distance" = −‖p − goal‖ and
/// "effort" = −‖a_clipped‖²; the env's own reward is distance + effort_weight·effort; a crash (leaving the box)
/// terminates with the term "crash" = −1 per remaining step of the horizon.
class PointMassEnv : public Env {
 public:
  /// A point mass with valid options (EXO_DEMAND); the Env overrides follow the class comment.
  explicit PointMassEnv(const PointMassOptions& options = {});
  int observation_size() const override { return 4; }
  int action_size() const override { return 2; }
  std::vector<std::string> reward_term_names() const override { return {"distance", "effort", "crash"}; }
  std::vector<double> reset(std::uint64_t seed) override;
  StepResult step(std::span<const double> action) override;
  std::optional<std::vector<double>> snapshot_state() const override;
  void restore_state(std::span<const double> state) override;
  std::optional<std::vector<double>> current_observation() const override { return observation(); }

  /// A PD controller that brings the mass to `target` (the scripted expert of the GAIL test).
  static std::array<double, 2> pd_action(const std::vector<double>& obs, const std::array<double, 2>& target);

 private:
  PointMassOptions o_;
  std::array<double, 4> s_{};  // x, y, vx, vy
  int t_ = 0;
  std::vector<double> observation() const { return {s_[0], s_[1], s_[2], s_[3]}; }
};

}  // namespace exo::rl
