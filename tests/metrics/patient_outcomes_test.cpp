#include "metrics/patient_outcomes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.h"
#include "metrics/comparison.h"
#include "synthetic_walker.h"

namespace exo::metrics {
namespace {

using std::numbers::pi;
using testing::make_walker;
using testing::WalkerSpec;

constexpr double kDeg = 180.0 / pi;

PatientOptions options_for(const WalkerSpec& s) {
  PatientOptions o;
  o.gait.body_mass = s.body_mass;
  o.gait.gravity = s.gravity;
  o.torque_limit = 50;
  return o;
}

/* the walker with an exoskeleton block (PatientOptions' default coordinates, all zero) */
Trajectory with_exo(Trajectory t) {
  t.exo_torque = make_block(
      "N*m", {"hip_flexion_r", "knee_angle_r", "hip_flexion_l", "knee_angle_l"}, t.samples());
  return t;
}

int column(const Trajectory& t, const char* name) { return t.exo_torque.find_column(name); }

TEST(PatientOutcomes, ConstantTorqueAndVelocityGiveKnownWork) {
  const WalkerSpec s;
  const PatientOptions o = options_for(s);
  Trajectory t = with_exo(make_walker(s));
  const GaitEvents ev = compute_gait_events(t, s.body_mass * s.gravity, o.gait.events);
  ASSERT_FALSE(ev.strides_r.empty());
  /* τ = 20 N·m at ω = 2 rad/s: P = 40 W over each stride of duration T */
  t.qdot.values.col(t.qdot.find_column("hip_flexion_r")).setConstant(2.0);
  t.exo_torque.values.col(column(t, "hip_flexion_r")).setConstant(20.0);
  ExoJoint j = compute_exo_joint(t, "hip_flexion_r", ev.strides_r, t.time[0], o);
  EXPECT_NEAR(j.positive_work, 40.0 * s.period / s.body_mass, 1e-6);
  EXPECT_DOUBLE_EQ(j.negative_work, 0.0);
  EXPECT_DOUBLE_EQ(j.mean_abs_torque, 20.0);
  EXPECT_DOUBLE_EQ(j.peak_abs_torque, 20.0);
  EXPECT_DOUBLE_EQ(j.limit_fraction, 0.0);
  /* the torque reversed: the same work, negative */
  t.exo_torque.values.col(column(t, "hip_flexion_r")).setConstant(-20.0);
  j = compute_exo_joint(t, "hip_flexion_r", ev.strides_r, t.time[0], o);
  EXPECT_DOUBLE_EQ(j.positive_work, 0.0);
  EXPECT_NEAR(j.negative_work, -40.0 * s.period / s.body_mass, 1e-6);
}

TEST(PatientOutcomes, SinusoidalPowerGivesEqualPositiveAndNegativeWork) {
  const WalkerSpec s;
  const PatientOptions o = options_for(s);
  Trajectory t = with_exo(make_walker(s));
  const GaitEvents ev = compute_gait_events(t, s.body_mass * s.gravity, o.gait.events);
  /* constant τ against the walker's ω = w A cos(θ): ∫ max(P, 0) over a stride = τ w A T / π = 2 τ A
   */
  const double tau = 30.0;
  t.exo_torque.values.col(column(t, "knee_angle_l")).setConstant(tau);
  const ExoJoint j = compute_exo_joint(t, "knee_angle_l", ev.strides_l, t.time[0], o);
  EXPECT_NEAR(j.positive_work, 2 * tau * s.knee_amp / s.body_mass, 1e-3 * j.positive_work);
  EXPECT_NEAR(j.negative_work, -j.positive_work, 1e-6 * j.positive_work);
}

TEST(PatientOutcomes, LimitFractionCountsSamplesAtEitherLimit) {
  const WalkerSpec s;
  const PatientOptions o = options_for(s);
  Trajectory t = with_exo(make_walker(s));
  const Eigen::Index n = t.samples();
  auto tau = t.exo_torque.values.col(column(t, "hip_flexion_l"));
  tau.setConstant(49.9);  // near the limit, not at it
  for (Eigen::Index k = 0; k < n; k += 7) tau[k] = (k / 7) % 2 == 0 ? 50.0 : -50.0;
  const Eigen::Index at = (n + 6) / 7;
  const ExoJoint j = compute_exo_joint(t, "hip_flexion_l", {}, t.time[0], o);
  EXPECT_DOUBLE_EQ(j.limit_fraction, static_cast<double>(at) / static_cast<double>(n));
  EXPECT_DOUBLE_EQ(j.peak_abs_torque, 50.0);
  EXPECT_TRUE(std::isnan(j.positive_work)) << "no stride: no work per stride";
  /* only the samples from t_from on */
  const double t_from = t.time[0] + 1.0;
  Eigen::Index kept = 0, kept_at = 0;
  for (Eigen::Index k = 0; k < n; ++k)
    if (t.time[k] >= t_from) ++kept, kept_at += std::abs(tau[k]) == 50.0;
  EXPECT_DOUBLE_EQ(compute_exo_joint(t, "hip_flexion_l", {}, t_from, o).limit_fraction,
                   static_cast<double>(kept_at) / static_cast<double>(kept));
}

TEST(PatientOutcomes, NoExoskeletonIsZeroTorqueAndWork) {
  const WalkerSpec s;
  const PatientOptions o = options_for(s);
  const Trajectory t = make_walker(s);  // no exo_torque block
  const GaitMetrics g = compute_gait_metrics(t, o.gait);
  const PatientOutcomes p =
      compute_patient_outcomes(t, g, 1.5, make_cycle_reference({t}, o.gait), o);
  ASSERT_EQ(p.exo.size(), 4u);
  for (const ExoJoint& j : p.exo) {
    EXPECT_EQ(j.positive_work, 0.0);
    EXPECT_EQ(j.negative_work, 0.0);
    EXPECT_EQ(j.mean_abs_torque, 0.0);
    EXPECT_EQ(j.peak_abs_torque, 0.0);
    EXPECT_EQ(j.limit_fraction, 0.0);
  }
  EXPECT_EQ(p.metabolic_cost, 1.5);
  EXPECT_EQ(p.cost_of_transport, g.cost_of_transport);
  EXPECT_EQ(p.stride_length, g.stride_length);
  EXPECT_EQ(p.peak_grf_si, g.symmetry.peak_grf_si);
  /* a symmetric walker: steps of half a stride, equal stance times */
  EXPECT_NEAR(p.step_length_r, 0.5 * s.speed * s.period, 1e-6);
  EXPECT_NEAR(p.step_length_l, 0.5 * s.speed * s.period, 1e-6);
  EXPECT_NEAR(p.step_length_si, 0.0, 1e-4);
  EXPECT_NEAR(p.stance_time_r, p.stance_time_l, 1e-6);
  EXPECT_NEAR(p.stance_time_si, 0.0, 1e-4);
  EXPECT_NEAR(p.rmse_knee, 0.0, 1e-12);
  /* named: 2 metabolic, 5 per exo joint, 14 more */
  EXPECT_EQ(p.named(o).size(), 2u + 4 * 5 + 14);
  EXPECT_EQ(p.named(o)[2].name, "exo_hip_flexion_r_positive_work");
}

TEST(PatientOutcomes, RmseOfAKnownOffsetInDegrees) {
  const WalkerSpec s;
  const PatientOptions o = options_for(s);
  const Trajectory h = make_walker(s);
  const CycleReference ref = make_cycle_reference({h}, o.gait);
  /* knee angles of both legs offset by c, the right ankle by 2c: knee RMSE c, ankle RMSE 2c/√2
   * (pooled) */
  const double c = 0.05;
  Trajectory x = h;
  x.q.values.col(x.q.find_column("knee_angle_r")).array() += c;
  x.q.values.col(x.q.find_column("knee_angle_l")).array() += c;
  x.q.values.col(x.q.find_column("ankle_angle_r")).array() += 2 * c;
  const PatientOutcomes p = compute_patient_outcomes(x, compute_gait_metrics(x, o.gait), 0, ref, o);
  EXPECT_NEAR(p.rmse_knee, c * kDeg, 1e-9);
  EXPECT_NEAR(p.rmse_ankle, std::sqrt(2.0) * c * kDeg, 1e-9);
  EXPECT_NEAR(p.rmse_hip, 0.0, 1e-9);
  EXPECT_NEAR(p.rmse_pelvis_tilt, 0.0, 1e-9);
  /* a healthy reference without strides (a window shorter than a stride): no RMSE, no error */
  WalkerSpec brief = s;
  brief.duration = 0.8;
  const CycleReference none = make_cycle_reference({make_walker(brief)}, o.gait);
  EXPECT_EQ(none.right.size(), 0);
  const PatientOutcomes q =
      compute_patient_outcomes(x, compute_gait_metrics(x, o.gait), 0, none, o);
  EXPECT_TRUE(std::isnan(q.rmse_knee));
  EXPECT_TRUE(std::isnan(q.rmse_pelvis_tilt));
}

TEST(PatientOutcomes, PeakKneeFlexionInSwing) {
  const WalkerSpec s;
  const PatientOptions o = options_for(s);
  Trajectory t = make_walker(s);
  /* knees held at −0.5 rad (flexion negative), the right one at −0.9 rad at one instant of each
   * swing */
  t.q.values.col(t.q.find_column("knee_angle_r")).setConstant(-0.5);
  t.q.values.col(t.q.find_column("knee_angle_l")).setConstant(-0.5);
  const GaitEvents ev = compute_gait_events(t, s.body_mass * s.gravity, o.gait.events);
  int swings_r = 0, swings = 0;
  for (const Stride& st : ev.strides_r) {
    if (!std::isfinite(st.toe_off)) continue;
    ++swings_r;
    for (Eigen::Index k = 0; k < t.samples(); ++k)
      if (t.time[k] > st.toe_off + 0.05) {
        t.q.values(k, t.q.find_column("knee_angle_r")) = -0.9;
        break;
      }
  }
  for (const Stride& st : ev.strides_l) swings += std::isfinite(st.toe_off);
  swings += swings_r;
  ASSERT_GT(swings_r, 0);
  const PatientOutcomes p = compute_patient_outcomes(t, compute_gait_metrics(t, o.gait), 0,
                                                     make_cycle_reference({t}, o.gait), o);
  EXPECT_NEAR(p.peak_knee_flexion_swing,
              kDeg * (0.9 * swings_r + 0.5 * (swings - swings_r)) / swings, 1e-9);
}

TEST(PatientOutcomes, RefusesBadOptionsAndMissingColumns) {
  const WalkerSpec s;
  PatientOptions o = options_for(s);
  const Trajectory t = with_exo(make_walker(s));
  o.torque_limit = 0;
  EXPECT_THROW(compute_exo_joint(t, "hip_flexion_r", {}, 0, o), InputError);
  o.torque_limit = 50;
  try {
    compute_exo_joint(t, "ankle_angle_r", {}, 0, o);
    FAIL() << "no exo_torque column ankle_angle_r";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("exo_torque"), std::string::npos) << e.what();
  }
  o.exo_coordinates = {"pelvis_tilt"};
  EXPECT_THROW(compute_patient_outcomes(t, compute_gait_metrics(t, o.gait), 0,
                                        make_cycle_reference({t}, o.gait), o),
               InputError);
}

/* the per-feature terms of the MSE and the standardised MSE sum to them, and only the changed joint
 * carries them */
TEST(PatientOutcomes, FeatureBreakdownSumsToTheMseAndNamesTheJoint) {
  const WalkerSpec s;
  ComparisonOptions co;
  co.body_mass = s.body_mass;
  co.gravity = s.gravity;
  const Trajectory h = make_walker(s);
  const Reference ref = make_reference({h}, co);
  Trajectory x = h;
  const double c = 0.1;
  x.q.values.col(x.q.find_column("knee_angle_l")).array() += c;
  for (Alignment a : kAllAlignments) {
    const Comparison cmp = compare_to_reference(ref, x, a);
    ASSERT_EQ(cmp.mse_by_feature.size(), 7);
    EXPECT_NEAR(cmp.mse_by_feature.sum(), cmp.mse, 1e-12) << to_string(a);
    EXPECT_NEAR(cmp.standardised_mse_by_feature.sum(), cmp.standardised_mse, 1e-9) << to_string(a);
    const std::vector<NamedValue> named = feature_breakdown(cmp, co);
    ASSERT_EQ(named.size(), 7u + 17u);
    if (a == Alignment::kDtw)
      continue;  // the warping path may pair other rows: only the sums are exact
    for (std::size_t f = 0; f < 7; ++f) {
      if (named[f].name == "mse_q_knee_angle_l") {
        EXPECT_NEAR(named[f].value, c * c, 1e-12) << to_string(a);
      } else {
        EXPECT_NEAR(named[f].value, 0.0, 1e-20) << named[f].name << " " << to_string(a);
      }
    }
  }
}

}  // namespace
}  // namespace exo::metrics
