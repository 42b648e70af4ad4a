#include "gait/measures.h"

#include <gtest/gtest.h>

#include <cmath>

#include "gait/recorder.h"

namespace exo::gait {
namespace {

constexpr double kTol = 1e-12;

/* n samples at spacing dt; everything 0 until filled in */
Trajectory blank(std::size_t n, double dt) {
  /* the recorder's blocks with n zero rows */
  Trajectory t = Recorder({"m_r", "m_l"}).trajectory(0, false, 0);
  for (const auto& [name, member] : kTrajectoryBlocks) {
    Block& b = t.*member;
    b.values = RowMatrix::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(b.columns.size()));
  }
  t.gait_state = make_block("1", {"r", "l"}, static_cast<Eigen::Index>(n));
  t.time.resize(static_cast<Eigen::Index>(n));
  for (std::size_t r = 0; r < n; ++r) t.time[static_cast<Eigen::Index>(r)] = static_cast<double>(r) * dt;
  return t;
}

void set(Block& s, std::size_t row, const std::string& col, double v) {
  const int c = s.find_column(col);
  ASSERT_GE(c, 0) << col;
  s.values(static_cast<Eigen::Index>(row), c) = v;
}

TEST(Measures, ThresholdSemantics) {
  EXPECT_EQ(apply_threshold(0.03, 0.05, 0), 0.0);
  EXPECT_EQ(apply_threshold(0.2, 0.05, 0), 0.2);
  EXPECT_NEAR(apply_threshold(0.06, 0.05, 0.02), 0.06 * 0.01 / 0.02, kTol);
  EXPECT_EQ(apply_threshold(0.08, 0.05, 0.02), 0.08);
}

TEST(Measures, CostOfTransportIsEnergyPerMassAndDistance) {
  Trajectory t = blank(5, 0.5);  // 0 … 2 s
  for (std::size_t r = 0; r < 5; ++r) {
    t.metabolic_power.values(static_cast<Eigen::Index>(r), 0) = 100;
    set(t.com_position, r, "x", 0.75 * static_cast<double>(r));  // 3 m in 2 s
  }
  EXPECT_NEAR(compute_cost_of_transport(t, 50), 200.0 / (50 * 3), kTol);
  /* a ramp in power is integrated with trapezoids: ∫ over [0, 2] of 100 r = 0, 50, ..., 200 → 200 J
   */
  for (std::size_t r = 0; r < 5; ++r) t.metabolic_power.values(static_cast<Eigen::Index>(r), 0) = 50.0 * static_cast<double>(r);
  EXPECT_NEAR(compute_cost_of_transport(t, 50), 200.0 / (50 * 3), kTol);
  /* less than 1 m travelled: divided by 1 m */
  for (std::size_t r = 0; r < 5; ++r) set(t.com_position, r, "x", 0.1 * static_cast<double>(r));
  EXPECT_NEAR(compute_cost_of_transport(t, 50), 200.0 / 50, kTol);
}

TEST(Measures, AnkleRangeIsMeanSquaredDegreesOutside) {
  Trajectory t = blank(3, 0.1);
  set(t.q, 0, "ankle_angle_r", 0.0);
  set(t.q, 1, "ankle_angle_r", 70.0 * M_PI / 180);
  set(t.q, 2, "ankle_angle_r", -65.0 * M_PI / 180);
  EXPECT_NEAR(compute_dof_range_penalty(t, "ankle_angle_r", -60, 60), (100.0 + 25.0) / 3, 1e-9);
  EXPECT_EQ(compute_dof_range_penalty(t, "ankle_angle_l", -60, 60), 0.0);
}

TEST(Measures, KneeLimitTorqueAndGrf) {
  Trajectory t = blank(3, 1.0);  // t = 0, 1, 2
  set(t.limit_torque, 0, "knee_angle_r", -10);
  set(t.limit_torque, 2, "knee_angle_r", 4);
  EXPECT_NEAR(compute_limit_torque_penalty(t, "knee_angle_r"), 14.0 / 3, kTol);
  const double bw = 100;
  set(t.grf_r, 0, "y", 300);  // before start_time: ignored
  set(t.grf_r, 1, "y", 120);
  set(t.grf_l, 1, "y", 50);  // 1.7 BW → 0.2 over
  set(t.grf_r, 2, "x", 30);
  set(t.grf_r, 2, "y", 40);  // |F| = 50 N = 0.5 BW → 0
  EXPECT_NEAR(compute_grf_penalty(t, bw, 1.5, 1.0), 0.1, kTol);
}

/* COM at speed v, feet ahead/behind by constants; steps of alternating legs every 0.5 s (+ a bounce
   50 ms after the step at 2.0 s that the 0.1 s minimum step duration must ignore) */
Trajectory walking(double v, double end) {
  const double dt = 0.01;
  const std::size_t n = static_cast<std::size_t>(std::lround(end / dt)) + 1;
  Trajectory t = blank(n, dt);
  for (std::size_t r = 0; r < n; ++r) {
    const double time = t.time[static_cast<Eigen::Index>(r)];
    set(t.com_position, r, "x", v * time);
    set(t.foot_position, r, "calcn_r_x", v * time + 0.3);
    set(t.foot_position, r, "calcn_l_x", v * time - 0.1);
    const int phase = static_cast<int>(std::floor(time / 0.5 + 1e-9));  // step k begins at 0.5 k
    const bool right = phase % 2 == 1;
    set(right ? t.grf_r : t.grf_l, r, "y", phase >= 1 ? 500.0 : 0.0);
    const bool bounce = std::abs(time - 2.03) < 1e-9;
    if (bounce) set(t.grf_r, r, "y", 0.0), set(t.grf_l, r, "y", 0.0);
  }
  return t;
}

TEST(Measures, GaitMeasureOnSyntheticSteps) {
  GaitMeasureOptions o;
  o.min_velocity = 1.0;
  /* steps at 0.5 (1st leg loaded), 1.0, ..., 4.0 s: 8 steps; 2 initiation steps; 6 measured of 0.5
   * s each */
  const GaitMeasureResult slow = compute_gait_measure(walking(0.8, 4.0), 1000, 4.0, o);
  EXPECT_EQ(slow.steps, 8);
  EXPECT_NEAR(slow.measured_time, 3.0, 1e-9);
  EXPECT_NEAR(slow.result, 1 - 0.8, 1e-9);  // norm = 1 − |0.8 − 1| / 1
  /* fast enough: 0 */
  EXPECT_NEAR(compute_gait_measure(walking(1.2, 4.0), 1000, 4.0, o).result, 0.0, 1e-9);
  /* ended 2 s early: the missing time counts as norm 0 → 1 − 3·0.8 / (3 + 2) */
  EXPECT_NEAR(compute_gait_measure(walking(0.8, 4.0), 1000, 6.0, o).result, 1 - 2.4 / 5.0, 1e-9);
  /* standing still at full duration: norm 0 per step → 1 */
  EXPECT_NEAR(compute_gait_measure(walking(0.0, 4.0), 1000, 4.0, o).result, 1.0, 1e-9);
  /* below a min velocity of 0.5: the velocity is normalised by max(min_velocity, 0.1) */
  o.min_velocity = 0.5;
  EXPECT_NEAR(compute_gait_measure(walking(0.3, 4.0), 1000, 4.0, o).result, 1 - (1 - 0.2 / 0.5),
              1e-9);
  /* going backwards fast: the norm is clamped at −1 → result 2 */
  o.min_velocity = 1.0;
  EXPECT_NEAR(compute_gait_measure(walking(-2.0, 4.0), 1000, 4.0, o).result, 2.0, 1e-9);
}

TEST(Measures, AverageSpeedAndObjectiveSum) {
  Trajectory t = walking(0.8, 4.0);
  EXPECT_NEAR(compute_average_speed(t, 2.0), 0.8, 1e-9);
  t.metabolic_power.values.setConstant(300);
  ObjectiveOptions o;
  o.max_duration = 4.0;
  o.target_speed = 1.2;
  const double mass = 75, bw = 1000;
  const ObjectiveTerms m = compute_objective(t, mass, bw, o);
  EXPECT_NEAR(m.raw_gait, 0.2, 1e-9);
  EXPECT_NEAR(m.gait, 100 * 0.2, 1e-7);
  EXPECT_NEAR(m.cost_of_transport, 300.0 * 4 / (mass * 3.2), 1e-9);
  EXPECT_NEAR(m.effort, 0.1 * m.cost_of_transport, 1e-12);
  EXPECT_NEAR(m.speed, 100 * 0.4 * 0.4, 1e-9);
  EXPECT_NEAR(m.speed_residual, 10 * (0.8 - 1.2), 1e-9);
  EXPECT_EQ(m.ankle, 0.0);
  EXPECT_EQ(m.knee, 0.0);
  EXPECT_EQ(m.grf, 0.0);  // 500 N ≤ 1.5 BW
  EXPECT_NEAR(m.total, m.gait + m.effort + m.speed, 1e-12);
  double sq = 0;
  for (double r : m.residuals()) sq += r * r;
  EXPECT_NEAR(sq, m.total, 1e-9);
  EXPECT_EQ(m.residuals().size(), objective_term_names().size());
  /* below the gait threshold the gait term vanishes */
  const ObjectiveTerms fast = compute_objective(walking(1.2, 4.0), mass, bw, o);
  EXPECT_EQ(fast.gait, 0.0);
}

}  // namespace
}  // namespace exo::gait
