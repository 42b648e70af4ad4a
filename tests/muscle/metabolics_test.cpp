#include "muscle/metabolics.h"

#include <gtest/gtest.h>

namespace exo::muscle {
namespace {

/* Hand-computed with the EffortMeasure formulas (model-spec §2.4) for F_max = 1000 N, l_opt = 0.1
 * m: m = 1000 / 0.25e6 · 1059.7 · 0.1 = 0.42388 kg. */
MetabolicInput input(double u, double a, double l_norm, double v, double force, double f_act) {
  MetabolicInput in;
  in.max_isometric_force = 1000;
  in.optimal_fiber_length = 0.1;
  in.excitation = u;
  in.activation = a;
  in.fiber_length = l_norm * 0.1;
  in.fiber_velocity = v;
  in.force = force;
  in.active_fiber_force = f_act;
  return in;
}

TEST(Metabolics, Wang2012HandComputed) {
  const MetabolicParams p;
  EXPECT_NEAR(muscle_mass(p, 1000, 0.1), 0.42388, 1e-12);
  /* u = a = 1, l̃ = 1 (g = 1), shortening at 0.2 m/s with F = 500 N, F_act = 400 N:
   * 0.42388 (86.5 + 92.5) + 0.25·500·0.2 + 400·0.2 = 180.87452 W. */
  EXPECT_NEAR(compute_wang2012_power(p, input(1, 1, 1, -0.2, 500, 400)), 180.87452, 1e-9);
  /* Lengthening: no shortening-heat or work terms; l̃ = 0.8 → g = 0.8. */
  EXPECT_NEAR(compute_wang2012_power(p, input(0.5, 0.3, 0.8, 0.1, 300, 250)), 21.99808501264152,
              1e-9);
  /* l̃ = 1.2 → g = 0.6. */
  EXPECT_NEAR(compute_wang2012_power(p, input(0.2, 0.2, 1.2, -0.05, 100, 80)), 12.848081569399014,
              1e-9);
  /* l̃ ≥ 1.5 → g = 0 (only the excitation term); l̃ < 0.5 → g = 0.5. */
  EXPECT_NEAR(compute_wang2012_power(p, input(0.2, 0.2, 1.6, 0.0, 100, 80)), 3.9993423690549412,
              1e-9);
  EXPECT_NEAR(compute_wang2012_power(p, input(0.2, 0.2, 0.3, 0.0, 100, 80)), 6.998291702675003,
              1e-9);
  /* Basal: 1.51 · 74.5314 kg = 112.54 W (model-spec §8). */
  EXPECT_NEAR(wang2012_basal_power(74.5314), 112.542414, 1e-9);
}

TEST(Metabolics, Uchida2016HandComputed) {
  const MetabolicParams p;
  MetabolicInput in = input(0.6, 0.4, 0.9, -0.3, 250, 200);
  in.active_force_length = 0.95;  // unused for l̃ ≤ 1
  EXPECT_NEAR(compute_uchida2016_power(p, in), 106.83730341538087, 1e-9);
  /* Lengthening with negative work larger than the heat: the total is clamped to 0 via the
   * shortening heat. */
  MetabolicInput neg = input(0.2, 0.5, 1.2, 0.2, 350, 300);
  neg.active_force_length = 0.8;
  EXPECT_NEAR(compute_uchida2016_power(p, neg), 0.0, 1e-9);
  EXPECT_NEAR(uchida2016_basal_power(74.5314), 89.43768, 1e-9);
}

}  // namespace
}  // namespace exo::muscle
