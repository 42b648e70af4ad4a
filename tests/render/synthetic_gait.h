// A synthetic gait for render tests and bench_render_speed (NOT a simulation result): sinusoidal
// joint angles, the left leg half a cycle behind the right, the pelvis lowered so the lowest
// contact sphere touches the ground, activations cycling per muscle, and a vertical GRF of one body
// weight on each foot during its stance (phase 0-0.6 of its own cycle, so heel strikes are at whole
// cycles).
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/trajectory.h"
#include "model/kinematics.h"
#include "model/model_spec.h"
#include "render/scene.h"

namespace exo::testing {

/// A variant of the synthetic gait: knee flexion factor (1 = "healthy"; smaller = stiffer) and hip
/// bias [rad].
struct SyntheticGait {
  double knee = 1.0;
  double hip_bias = 0.0;
  double speed = 1.2;        ///< [m/s]
  double stride_time = 1.1;  ///< [s]
};

/// The pose at cycle phase phi (0 = right heel strike) of a gait started at pelvis_tx = 0.
inline render::Pose synthetic_pose(const model::ModelSpec& spec, double phi,
                                   const SyntheticGait& g) {
  constexpr double kPi = 3.14159265358979323846;
  auto leg = [&](double p, const std::string& side) {
    p -= std::floor(p);
    const double hip = 0.45 * std::cos(2 * kPi * p) + 0.1 + g.hip_bias;
    const double swing = std::pow(std::max(0.0, std::sin(2 * kPi * (p - 0.55))), 2);
    const double loading = p < 0.4 ? std::pow(std::sin(2 * kPi * p / 0.4 / 2), 2) : 0.0;
    const double knee = -g.knee * (0.15 + 0.5 * swing + 0.2 * loading);
    const double ankle = 0.2 * std::sin(2 * kPi * (p - 0.1)) - 0.05;
    return std::vector<model::NamedValue>{
        {"hip_flexion_" + side, hip}, {"knee_angle_" + side, knee}, {"ankle_angle_" + side, ankle}};
  };
  std::vector<model::NamedValue> v = leg(phi, "r");
  for (const auto& x : leg(phi + 0.5, "l")) v.push_back(x);
  v.push_back({"pelvis_tx", g.speed * g.stride_time * phi});
  v.push_back({"pelvis_tilt", -0.05 + 0.02 * std::sin(4 * kPi * phi)});
  render::Pose pose;
  pose.q = model::make_coordinates(spec, v);
  const auto poses = model::compute_body_poses(spec, pose.q);
  double lowest = 1e9;
  for (const auto& s : spec.contact.spheres) {
    std::size_t b = 0;
    while (spec.bodies[b].name != s.body) ++b;
    lowest = std::min(lowest, model::to_ground(poses[b], s.location)[1] - s.radius);
  }
  pose.q[static_cast<std::size_t>(model::find_coordinate_index(spec, "pelvis_ty"))] -= lowest;
  pose.activation.resize(spec.muscles.size());
  for (std::size_t m = 0; m < spec.muscles.size(); ++m) {
    const double p = spec.muscles[m].side == model::Side::kLeft ? phi + 0.5 : phi;
    pose.activation[m] = std::clamp(
        0.5 + 0.5 * std::sin(2 * kPi * (p + 0.13 * static_cast<double>(m % 7))), 0.0, 1.0);
  }
  return pose;
}

/// `duration` seconds of the gait sampled every `dt` as a Trajectory (time, q, activation, grf_r,
/// grf_l); `phase0` shifts the start.
inline Trajectory synthetic_trajectory(const model::ModelSpec& spec, const SyntheticGait& g,
                                       double duration, double dt, double phase0 = 0.0) {
  const Eigen::Index n = static_cast<Eigen::Index>(std::floor(duration / dt)) + 1;
  std::vector<std::string> qcols(kTrajectoryCoordinates.begin(), kTrajectoryCoordinates.end());
  std::vector<std::string> mcols;
  for (const model::Muscle& m : spec.muscles) mcols.push_back(m.name);
  Trajectory t;
  t.time.resize(n);
  t.q = make_block("rad|m", qcols, n);
  t.activation = make_block("1", mcols, n);
  t.grf_r = make_block("N", {"x", "y", "z"}, n);
  t.grf_l = make_block("N", {"x", "y", "z"}, n);
  const double weight = model::total_mass(spec) * 9.80665;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double time = dt * static_cast<double>(i);
    const double phi = phase0 + time / g.stride_time;
    const render::Pose p = synthetic_pose(spec, phi, g);
    t.time[i] = time;
    for (std::size_t c = 0; c < qcols.size(); ++c) {
      t.q.values(i, static_cast<Eigen::Index>(c)) =
          p.q[static_cast<std::size_t>(model::find_coordinate_index(spec, qcols[c]))];
    }
    for (std::size_t m = 0; m < mcols.size(); ++m)
      t.activation.values(i, static_cast<Eigen::Index>(m)) = p.activation[m];
    const double pr = phi - std::floor(phi), pl = phi + 0.5 - std::floor(phi + 0.5);
    t.grf_r.values(i, 1) = pr < 0.6 ? weight : 0.0;
    t.grf_l.values(i, 1) = pl < 0.6 ? weight : 0.0;
  }
  t.duration = duration;
  return t;
}

}  // namespace exo::testing
