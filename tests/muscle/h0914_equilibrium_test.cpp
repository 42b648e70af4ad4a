// Cross-check of the muscle kernels on the real H0914v3 geometry: at the SCONE initial states every MTU
// can be equilibrated (SCONE initial_equilibration_activation 0.05) to 1e-6, and the fibres land in the
// working range of the force-length curve.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "io/yaml.h"
#include "model/kinematics.h"
#include "model/model_spec.h"
#include "muscle/curves.h"
#include "muscle/hill.h"

namespace exo::muscle {
namespace {

MuscleParams to_params(const model::Muscle& m) {
  MuscleParams p;
  p.max_isometric_force = m.max_isometric_force;
  p.optimal_fiber_length = m.optimal_fiber_length;
  p.tendon_slack_length = m.tendon_slack_length;
  p.pennation_angle = m.pennation_angle;
  p.max_contraction_velocity = m.max_contraction_velocity;
  p.fiber_damping = m.fiber_damping;
  return p;
}

TEST(H0914Equilibrium, InitialStatesEquilibrate) {
  const model::ModelSpec spec = model::make_model_spec(
      io::load_yaml_file(std::string(EXO_SOURCE_DIR) + "/data/models/h0914v3.yaml"));
  for (const model::InitialState& s : spec.initial_states) {
    const std::vector<double> q = model::make_coordinates(spec, s.values);
    for (const model::Muscle& m : spec.muscles) {
      SCOPED_TRACE(s.name + " " + m.name);
      const MuscleParams p = to_params(m);
      const double lmtu = model::compute_mtu_length(spec, m, q);
      for (double a : {0.05, 0.5}) {
        const EquilibriumResult r = compute_fiber_equilibrium(p, lmtu, a);
        EXPECT_TRUE(r.converged);
        EXPECT_LT(std::abs(r.residual), 1e-6);
        const double l = r.fiber_length / p.optimal_fiber_length;
        EXPECT_GT(l, 0.4);
        EXPECT_LT(l, 1.7);
        /* The tendon carries the fibre force: F_T ≥ 0 and the MTU balance holds. */
        const MuscleOutput o = compute_muscle_output(p, lmtu, 0, r.fiber_length, a);
        EXPECT_NEAR(o.tendon_length + o.fiber_length * o.cos_pennation, lmtu, 1e-12);
        EXPECT_GE(o.tendon_force, 0);
      }
    }
  }
}

}  // namespace
}  // namespace exo::muscle
