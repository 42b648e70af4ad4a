// A synthetic walker with closed-form gait: sinusoidal joint angles, half-sine vertical GRF per
// stance, constant forward speed. Shared by the metrics tests.
#pragma once

#include <cmath>
#include <numbers>

#include "core/trajectory.h"

namespace exo::metrics::testing {

/// Parameters of the synthetic gait (right heel strikes at t_strike + k·period, left half a period
/// later; the gait is periodic, so a foot in stance at the first sample starts loaded).
struct WalkerSpec {
  double duration = 6.0;                    ///< [s]
  double dt = 0.005;                        ///< sample period [s]
  double speed = 1.2;                       ///< forward pelvis speed [m/s]
  double period = 1.1;                      ///< stride time [s]
  double t_strike = 0.3;                    ///< first right heel strike of the contact model [s]
  double stance = 0.66;                     ///< stance duration [s]
  double peak_bw = 1.2;                     ///< peak vertical GRF [BW]
  double body_mass = 75.0;                  ///< [kg]
  double gravity = 9.80665;                 ///< [m/s²]
  double hip_amp_r = 0.5, hip_amp_l = 0.5;  ///< hip amplitude [rad]
  double knee_amp = 0.6;                    ///< [rad]
  double ankle_amp = 0.25;                  ///< [rad]
  double pelvis_amp = 0.05;                 ///< pelvis tilt amplitude (twice per stride) [rad]
  double metabolic_total = 300.0;           ///< constant total metabolic power [W]
  double t0 = 0.0;                          ///< time of the first sample [s]
};

inline double body_weight(const WalkerSpec& s) { return s.body_mass * s.gravity; }

/// Phase of a leg whose heel strikes are at `strike` + k·period, in [0, 1).
inline double leg_phase(const WalkerSpec& s, double t, double strike) {
  const double u = (t - strike) / s.period;
  return u - std::floor(u);
}

inline Trajectory make_walker(const WalkerSpec& s) {
  using std::numbers::pi;
  const Eigen::Index n = static_cast<Eigen::Index>(std::llround(s.duration / s.dt)) + 1;
  Trajectory t;
  t.time.resize(n);
  const std::vector<std::string> coords(kTrajectoryCoordinates.begin(),
                                        kTrajectoryCoordinates.end());
  t.q = make_block("rad|m", coords, n);
  t.qdot = make_block("rad/s|m/s", coords, n);
  t.grf_r = make_block("N", {"x", "y", "z"}, n);
  t.grf_l = make_block("N", {"x", "y", "z"}, n);
  t.trunk_velocity = make_block("m/s", {"x", "y", "z"}, n);
  t.metabolic_power = make_block("W", {"soleus_r", "total"}, n);
  const double w = 2 * pi / s.period;
  const double strike[2] = {s.t_strike, s.t_strike + 0.5 * s.period};
  const double amp_hip[2] = {s.hip_amp_r, s.hip_amp_l};
  for (Eigen::Index k = 0; k < n; ++k) {
    const double tk = s.t0 + s.dt * static_cast<double>(k);
    t.time[k] = tk;
    auto& q = t.q.values;
    auto& u = t.qdot.values;
    q(k, 0) = s.pelvis_amp * std::sin(2 * w * (tk - strike[0]));
    u(k, 0) = 2 * w * s.pelvis_amp * std::cos(2 * w * (tk - strike[0]));
    q(k, 1) = s.speed * (tk - s.t0);
    u(k, 1) = s.speed;
    q(k, 2) = 0.95;
    for (int leg = 0; leg < 2; ++leg) {
      const double th = w * (tk - strike[leg]);
      const int c = 3 + 3 * leg;
      q(k, c) = amp_hip[leg] * std::sin(th);
      u(k, c) = w * amp_hip[leg] * std::cos(th);
      q(k, c + 1) = s.knee_amp * std::sin(th + 1.0);
      u(k, c + 1) = w * s.knee_amp * std::cos(th + 1.0);
      q(k, c + 2) = s.ankle_amp * std::sin(th + 2.0);
      u(k, c + 2) = w * s.ankle_amp * std::cos(th + 2.0);
      const double in_stance = leg_phase(s, tk, strike[leg]) * s.period;
      Block& grf = leg == 0 ? t.grf_r : t.grf_l;
      if (in_stance < s.stance)  // periodic from t = −∞ (the left foot is loaded at the start)
        grf.values(k, 1) = s.peak_bw * body_weight(s) * std::sin(pi * in_stance / s.stance);
      grf.values(k, 0) = 0.1 * grf.values(k, 1);
    }
    t.trunk_velocity.values(k, 0) = s.speed + 0.1 * std::sin(2 * w * tk);
    t.trunk_velocity.values(k, 1) = 0.05 * std::cos(2 * w * tk);
    t.metabolic_power.values(k, 0) = 40.0;
    t.metabolic_power.values(k, 1) = s.metabolic_total;
  }
  t.duration = s.duration;
  return t;
}

/// Detected heel-strike delay after the contact model's strike: the half-sine reaches on·BW after
/// stance·asin(on/peak)/π.
inline double strike_delay(const WalkerSpec& s, double on_bw) {
  return s.stance * std::asin(on_bw / s.peak_bw) / std::numbers::pi;
}

}  // namespace exo::metrics::testing
