#include "metrics/gait.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.h"
#include "synthetic_walker.h"

namespace exo::metrics {
namespace {

using std::numbers::pi;
using testing::make_walker;
using testing::WalkerSpec;

GaitOptions options_for(const WalkerSpec& s) {
  GaitOptions o;
  o.body_mass = s.body_mass;
  o.gravity = s.gravity;
  return o;
}

TEST(Gait, ConstantSpeedWalker) {
  const WalkerSpec s;
  const GaitOptions o = options_for(s);
  const GaitMetrics g = compute_gait_metrics(make_walker(s), o);
  EXPECT_EQ(g.strides_r, 5);
  EXPECT_EQ(g.strides_l, 4);
  EXPECT_NEAR(g.walking_speed, s.speed, 1e-9);
  EXPECT_NEAR(g.stride_time_r, s.period, 1e-6);
  EXPECT_NEAR(g.stride_time_l, s.period, 1e-6);
  EXPECT_NEAR(g.stride_time, s.period, 1e-6);
  EXPECT_NEAR(g.stride_length, s.speed * s.period, 1e-6);
  EXPECT_NEAR(g.stride_length_l, s.speed * s.period, 1e-6);
  EXPECT_NEAR(g.cadence, 120.0 / s.period, 1e-4);
  /* stance from the on-crossing after the strike to the off-crossing before the end of the
   * half-sine */
  const double on = o.events.on_threshold_bw, off = o.events.off_threshold_bw;
  const double stance =
      s.stance * (1 - std::asin(off / s.peak_bw) / pi - std::asin(on / s.peak_bw) / pi);
  EXPECT_NEAR(g.stance_r, 100 * stance / s.period, 1e-3);
  EXPECT_NEAR(g.stance_l, 100 * stance / s.period, 1e-3);
  /* the largest sample of a half-sine sampled every dt lies within one sample of the peak */
  const double sample_err = s.peak_bw * (1 - std::cos(pi * s.dt / s.stance));
  EXPECT_NEAR(g.peak_grf_r, s.peak_bw, sample_err + 1e-12);
  EXPECT_LE(g.peak_grf_r, s.peak_bw + 1e-12);
  /* constant power P over distance v·T: CoT = P / (m v) */
  EXPECT_NEAR(g.cost_of_transport, s.metabolic_total / (s.body_mass * s.speed), 1e-9);
  /* ROM of A sin over one period resampled at 101 points: 2A within the grid error */
  const double grid = 1 - std::cos(pi / 100);
  EXPECT_NEAR(g.rom.hip_flexion_r, 2 * s.hip_amp_r, 2 * s.hip_amp_r * grid + 1e-9);
  EXPECT_NEAR(g.rom.knee_angle_l, 2 * s.knee_amp, 2 * s.knee_amp * grid + 1e-9);
  EXPECT_NEAR(g.rom.ankle_angle_r, 2 * s.ankle_amp, 2 * s.ankle_amp * grid + 1e-9);
  EXPECT_NEAR(g.rom.pelvis_tilt, 2 * s.pelvis_amp, 2 * s.pelvis_amp * grid * 4 + 1e-9);
}

TEST(Gait, OtherSpeedAndPeriod) {
  WalkerSpec s;
  s.speed = 0.8;
  s.period = 1.4;
  s.stance = 0.9;
  s.duration = 8.0;
  const GaitMetrics g = compute_gait_metrics(make_walker(s), options_for(s));
  EXPECT_NEAR(g.walking_speed, 0.8, 1e-9);
  EXPECT_NEAR(g.stride_time, 1.4, 1e-6);
  EXPECT_NEAR(g.stride_length, 0.8 * 1.4, 1e-6);
}

TEST(Gait, MirroredGaitIsPerfectlySymmetric) {
  const WalkerSpec s;
  const GaitMetrics g = compute_gait_metrics(make_walker(s), options_for(s));
  const GaitSymmetry& y = g.symmetry;
  EXPECT_NEAR(y.stride_time_si, 0.0, 1e-4);
  EXPECT_NEAR(y.stance_si, 0.0, 1e-3);
  EXPECT_NEAR(y.peak_grf_si, 0.0, 1e-9);
  EXPECT_NEAR(y.rom_hip_si, 0.0, 1e-6);
  EXPECT_NEAR(y.rom_knee_si, 0.0, 1e-6);
  EXPECT_NEAR(y.rom_ankle_si, 0.0, 1e-6);
  EXPECT_NEAR(y.profile_rms_hip, 0.0, 1e-4);
  EXPECT_NEAR(y.profile_rms_knee, 0.0, 1e-4);
  EXPECT_NEAR(y.profile_rms_ankle, 0.0, 1e-4);
}

TEST(Gait, AsymmetryIsMeasured) {
  WalkerSpec s;
  s.hip_amp_l = 2 * s.hip_amp_r;
  const GaitMetrics g = compute_gait_metrics(make_walker(s), options_for(s));
  /* SI = 200 |A − 2A| / 3A = 66.7 %; the mean profiles differ by A sin: RMS A/√2 */
  EXPECT_NEAR(g.symmetry.rom_hip_si, 200.0 / 3.0, 0.1);
  EXPECT_NEAR(g.symmetry.profile_rms_hip, s.hip_amp_r / std::sqrt(2.0), 0.01 * s.hip_amp_r);
  EXPECT_NEAR(g.symmetry.rom_knee_si, 0.0, 1e-6);
  EXPECT_NEAR(g.symmetry.profile_rms_knee, 0.0, 1e-4);
}

TEST(Gait, ConditionSummaryAndNames) {
  WalkerSpec a, b;
  b.speed = 1.0;
  const ConditionGait c = compute_condition_gait({make_walker(a), make_walker(b)}, options_for(a));
  ASSERT_EQ(c.rollouts.size(), 2u);
  const auto names = c.rollouts[0].named();
  ASSERT_EQ(names.size(), c.summary.size());
  for (std::size_t k = 0; k < names.size(); ++k) EXPECT_EQ(c.summary[k].name, names[k].name);
  const NamedStat* speed = nullptr;
  for (const auto& st : c.summary)
    if (st.name == "walking_speed") speed = &st;
  ASSERT_NE(speed, nullptr);
  EXPECT_EQ(speed->units, "m/s");
  EXPECT_NEAR(speed->stat.mean, 1.1, 1e-9);
  EXPECT_NEAR(speed->stat.sd, 0.2 / std::sqrt(2.0), 1e-9);
  EXPECT_EQ(speed->stat.n, 2);
}

TEST(Gait, NoStridesGivesNaNNotGarbage) {
  WalkerSpec s;
  s.duration = 1.0;  // one right heel strike only
  const GaitMetrics g = compute_gait_metrics(make_walker(s), options_for(s));
  EXPECT_EQ(g.strides_r, 0);
  EXPECT_TRUE(std::isnan(g.stride_time_r));
  EXPECT_TRUE(std::isnan(g.rom.hip_flexion_r));
  EXPECT_TRUE(std::isnan(g.symmetry.profile_rms_hip));
  EXPECT_NEAR(g.walking_speed, s.speed, 1e-9);  // over the whole episode
}

TEST(Gait, CycleProfileMeanAndSdOverRollouts) {
  WalkerSpec a, b;
  b.hip_amp_r = a.hip_amp_r + 0.1;
  const GaitOptions o = options_for(a);
  const CycleProfile p =
      compute_cycle_profile({make_walker(a), make_walker(b)}, {{"q", "hip_flexion_r"}}, "r", o);
  EXPECT_EQ(p.rollouts, 2);
  ASSERT_EQ(p.mean.rows(), 101);
  EXPECT_DOUBLE_EQ(p.percent[100], 100.0);
  /* the cycle starts at the detected heel strike, `delay` after the contact model's strike */
  const double delay = testing::strike_delay(a, o.events.on_threshold_bw);
  for (int pt : {0, 25, 60}) {
    const double phase = 2 * pi * (delay / a.period + pt / 100.0);
    const double va = a.hip_amp_r * std::sin(phase), vb = b.hip_amp_r * std::sin(phase);
    EXPECT_NEAR(p.mean(pt, 0), 0.5 * (va + vb), 1e-4) << pt;
    EXPECT_NEAR(p.sd(pt, 0), std::abs(va - vb) / std::sqrt(2.0), 1e-4) << pt;
  }
  EXPECT_THROW((void)compute_cycle_profile({make_walker(a)}, {{"q", "hip_flexion_r"}}, "x", o),
               InputError);
}

TEST(Gait, OptionsAreChecked) {
  const WalkerSpec s;
  GaitOptions o;
  EXPECT_TRUE(o.validate().has_value());  // body_mass missing
  EXPECT_THROW((void)compute_gait_metrics(make_walker(s), o), InputError);
  o = options_for(s);
  o.cycle_points = 1;
  EXPECT_TRUE(o.validate().has_value());
}

}  // namespace
}  // namespace exo::metrics
