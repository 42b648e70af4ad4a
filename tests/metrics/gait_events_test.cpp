#include "metrics/gait_events.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.h"
#include "synthetic_walker.h"

namespace exo::metrics {
namespace {

using std::numbers::pi;

TEST(GaitEvents, SinusoidalForceAtKnownCrossings) {
  /* F = max(0, A sin(ω t)): contact from the crossing of `on` after kT, to the crossing of `off`
   * before kT + T/2 */
  const double A = 800, T = 1.0, w = 2 * pi / T, on = 40, off = 16;
  const Eigen::Index n = 4001;
  const Eigen::VectorXd time = Eigen::VectorXd::LinSpaced(n, 0.0, 4.0);
  Eigen::VectorXd f(n);
  for (Eigen::Index k = 0; k < n; ++k) f[k] = std::max(0.0, A * std::sin(w * time[k]));
  const FootEvents ev = detect_foot_events(time, f, on, off);
  ASSERT_EQ(ev.heel_strikes.size(), 4u);
  ASSERT_EQ(ev.toe_offs.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(ev.heel_strikes[k], k * T + std::asin(on / A) / w, 1e-6) << k;
    EXPECT_NEAR(ev.toe_offs[k], k * T + T / 2 - std::asin(off / A) / w, 1e-6) << k;
  }
}

TEST(GaitEvents, HysteresisIgnoresChatterAndInitialContact) {
  const Eigen::VectorXd time = Eigen::VectorXd::LinSpaced(12, 0.0, 1.1);
  Eigen::VectorXd f(12);
  /* loaded at the start (no event), off, on, chatter between off and on (no event), off, on */
  f << 100, 100, 0, 0, 50, 30, 50, 30, 0, 0, 60, 60;
  const FootEvents ev = detect_foot_events(time, f, 40, 20);
  ASSERT_EQ(ev.heel_strikes.size(), 2u);
  ASSERT_EQ(ev.toe_offs.size(), 2u);
  EXPECT_NEAR(ev.toe_offs[0], 0.1 + 0.1 * (80.0 / 100.0), 1e-12);
  EXPECT_NEAR(ev.heel_strikes[0], 0.3 + 0.1 * (40.0 / 50.0), 1e-12);
  EXPECT_NEAR(ev.toe_offs[1], 0.7 + 0.1 * (10.0 / 30.0), 1e-12);
  EXPECT_NEAR(ev.heel_strikes[1], 0.9 + 0.1 * (40.0 / 60.0), 1e-12);
  /* a single threshold (no hysteresis) would have chattered */
  EXPECT_GT(detect_foot_events(time, f, 40, 39.9).heel_strikes.size(), 2u);
}

TEST(GaitEvents, ShortContactsAndFlightsAreDebounced) {
  /* 1 ms samples: a 10 ms scuff in the swing, a stance with a 10 ms bounce, a long stance */
  const Eigen::Index n = 1000;
  const Eigen::VectorXd time = Eigen::VectorXd::LinSpaced(n, 0.0, 0.999);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(n);
  auto load = [&](double a, double b) {
    for (Eigen::Index k = 0; k < n; ++k)
      if (time[k] >= a && time[k] < b) f[k] = 500;
  };
  load(0.100, 0.110);  // scuff
  load(0.300, 0.500);  // stance ...
  load(0.510, 0.650);  // ... with a bounce at 0.500–0.510
  load(0.800, 2.000);  // still loaded at the end
  const FootEvents raw = detect_foot_events(time, f, 40, 20);
  EXPECT_EQ(raw.heel_strikes.size(), 4u);
  const FootEvents ev = detect_foot_events(time, f, 40, 20, 0.05, 0.05);
  ASSERT_EQ(ev.heel_strikes.size(), 2u);
  ASSERT_EQ(ev.toe_offs.size(), 1u);
  EXPECT_NEAR(ev.heel_strikes[0], 0.300, 1e-3);
  EXPECT_NEAR(ev.toe_offs[0], 0.650, 1e-3);
  EXPECT_NEAR(ev.heel_strikes[1], 0.800, 1e-3);
}

TEST(GaitEvents, StridesAreFilteredAndGetTheirToeOff) {
  FootEvents ev;
  ev.heel_strikes = {0.1, 1.1, 1.2, 2.3, 6.0};
  ev.toe_offs = {0.7, 1.15, 1.9};
  GaitEventOptions o;
  const auto s = make_strides(ev, o);
  /* 0.1–1.1 (1.0 s), 1.2–2.3 (1.1 s); 1.1–1.2 too short, 2.3–6.0 too long */
  ASSERT_EQ(s.size(), 2u);
  EXPECT_DOUBLE_EQ(s[0].start, 0.1);
  EXPECT_DOUBLE_EQ(s[0].toe_off, 0.7);
  EXPECT_DOUBLE_EQ(s[1].start, 1.2);
  EXPECT_DOUBLE_EQ(s[1].toe_off, 1.9);
  EXPECT_DOUBLE_EQ(s[1].duration(), 1.1);
  EXPECT_EQ(make_strides(ev, o, 0.5).size(), 1u);
  o.min_stride_time = 0.05;
  EXPECT_EQ(make_strides(ev, o).size(), 3u);
}

TEST(GaitEvents, WalkerHeelStrikesOfBothLegs) {
  testing::WalkerSpec s;
  const Trajectory t = testing::make_walker(s);
  GaitEventOptions o;
  const GaitEvents ev = compute_gait_events(t, testing::body_weight(s), o);
  const double delay = testing::strike_delay(s, o.on_threshold_bw);
  ASSERT_GE(ev.right.heel_strikes.size(), 5u);
  ASSERT_GE(ev.left.heel_strikes.size(), 4u);
  for (std::size_t k = 0; k < ev.right.heel_strikes.size(); ++k)
    EXPECT_NEAR(ev.right.heel_strikes[k], s.t_strike + k * s.period + delay, 1e-4) << k;
  for (std::size_t k = 0; k < ev.left.heel_strikes.size(); ++k)
    EXPECT_NEAR(ev.left.heel_strikes[k], s.t_strike + (k + 0.5) * s.period + delay, 1e-4) << k;
  for (const Stride& st : ev.strides_r) EXPECT_NEAR(st.duration(), s.period, 1e-4);
  EXPECT_EQ(ev.strides_r.size(), ev.right.heel_strikes.size() - 1);
}

TEST(GaitEvents, InterpolationAndCycleInstants) {
  const Eigen::VectorXd time = Eigen::VectorXd::LinSpaced(5, 0.0, 2.0);
  RowMatrix x(5, 2);
  for (int k = 0; k < 5; ++k) x.row(k) << 3 * time[k] + 1, -time[k];
  Eigen::VectorXd at(4);
  at << -1.0, 0.25, 1.3, 5.0;
  RowMatrix out;
  interpolate_rows(time, x, at, out);
  ASSERT_EQ(out.rows(), 4);
  EXPECT_DOUBLE_EQ(out(0, 0), 1.0);  // clamped
  EXPECT_NEAR(out(1, 0), 1.75, 1e-14);
  EXPECT_NEAR(out(2, 1), -1.3, 1e-14);
  EXPECT_DOUBLE_EQ(out(3, 0), 7.0);  // clamped
  const Eigen::VectorXd c = cycle_instants({1.0, 2.0, 1.6}, 101);
  ASSERT_EQ(c.size(), 101);
  EXPECT_DOUBLE_EQ(c[0], 1.0);
  EXPECT_NEAR(c[50], 1.5, 1e-14);
  EXPECT_DOUBLE_EQ(c[100], 2.0);
}

TEST(GaitEvents, OptionsAreChecked) {
  GaitEventOptions o;
  EXPECT_EQ(o.validate(), std::nullopt);
  o.off_threshold_bw = o.on_threshold_bw;
  EXPECT_TRUE(o.validate().has_value());
  o = {};
  o.max_stride_time = o.min_stride_time;
  EXPECT_TRUE(o.validate().has_value());
  testing::WalkerSpec s;
  Trajectory t = testing::make_walker(s);
  o = {};
  o.on_threshold_bw = 2.0;
  EXPECT_THROW((void)compute_gait_events(t, 700, o), InputError);
  t.grf_l = Block{};
  EXPECT_THROW((void)compute_gait_events(t, 700, GaitEventOptions{}), InputError);
}

}  // namespace
}  // namespace exo::metrics
