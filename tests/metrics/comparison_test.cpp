#include "metrics/comparison.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "synthetic_walker.h"

namespace exo::metrics {
namespace {

using testing::make_walker;
using testing::WalkerSpec;

ComparisonOptions options_for(const WalkerSpec& s) {
  ComparisonOptions o;
  o.body_mass = s.body_mass;
  o.gravity = s.gravity;
  return o;
}

/* offsets every joint angle of q (the 7 features of the joint MSE) by c */
Trajectory offset_angles(Trajectory t, double c) {
  for (const auto& f : joint_angle_features())
    t.q.values.col(t.q.find_column(f.column)).array() += c;
  return t;
}

TEST(Comparison, IdenticalRolloutIsZeroUnderEveryAlignment) {
  const WalkerSpec s;
  const Trajectory h = make_walker(s);
  const Reference ref = make_reference({h}, options_for(s));
  EXPECT_EQ(ref.cycle_strides, 5);  // right strikes at 0.31, 1.41, …, 5.81 s
  for (Alignment a : kAllAlignments) {
    const Comparison c = compare_to_reference(ref, h, a);
    ASSERT_TRUE(c.valid) << to_string(a);
    EXPECT_NEAR(c.mse, 0.0, 1e-20) << to_string(a);
    EXPECT_NEAR(c.mae, 0.0, 1e-10) << to_string(a);
    EXPECT_NEAR(c.metabolic_difference, 0.0, 1e-14) << to_string(a);
    EXPECT_NEAR(c.trunk_velocity_mse, 0.0, 1e-20) << to_string(a);
    EXPECT_NEAR(c.grf_mse, 0.0, 1e-20) << to_string(a);
    EXPECT_NEAR(c.standardised_mse, 0.0, 1e-18) << to_string(a);
    EXPECT_NEAR(c.dissimilarity, 0.0, 1e-18) << to_string(a);
    EXPECT_GT(c.pairs, 100);
  }
  EXPECT_EQ(compare_to_reference(ref, h, Alignment::kGaitCycle).strides, 5);
}

TEST(Comparison, ConstantOffsetGivesFTimesCSquared) {
  const WalkerSpec s;
  const Trajectory h = make_walker(s);
  const Reference ref = make_reference({h}, options_for(s));
  const double c = 0.1;
  const Trajectory x = offset_angles(h, c);
  /* z-scored: Σ over the offset features of (c / σ_f)² (the 7 angles are q features of the full
   * set) */
  double z = 0;
  const auto full = full_joint_features();
  for (std::size_t f = 0; f < full.size(); ++f)
    if (full[f].block == "q" && full[f].column != "pelvis_ty")
      z += c * c /
           (ref.full_stats.sd[static_cast<Eigen::Index>(f)] *
            ref.full_stats.sd[static_cast<Eigen::Index>(f)]);
  for (Alignment a : {Alignment::kTime, Alignment::kGaitCycle}) {
    const Comparison r = compare_to_reference(ref, x, a);
    EXPECT_NEAR(r.mse, 7 * c * c, 1e-12) << to_string(a);
    EXPECT_NEAR(r.mae, 7 * c, 1e-12) << to_string(a);
    EXPECT_NEAR(r.standardised_mse, z, 1e-9) << to_string(a);
    EXPECT_NEAR(r.dissimilarity, z, 1e-9) << to_string(a);  // every other term is 0
  }
  /* DTW may warp to shave the offset a little, never beyond the unwarped error */
  const Comparison d = compare_to_reference(ref, x, Alignment::kDtw);
  EXPECT_LE(d.standardised_mse, z + 1e-9);
  EXPECT_GT(d.mse, 0.5 * 7 * c * c);
}

TEST(Comparison, DissimilarityTermsInIsolation) {
  const WalkerSpec s;
  const Trajectory h = make_walker(s);
  const Reference ref = make_reference({h}, options_for(s));
  const double bw = testing::body_weight(s);
  for (Alignment a : kAllAlignments) {
    SCOPED_TRACE(to_string(a));
    /* metabolic: +15 W total → 15 / m W/kg, nothing else */
    Trajectory m = h;
    m.metabolic_power.values.col(1).array() += 15.0;
    Comparison r = compare_to_reference(ref, m, a);
    EXPECT_NEAR(r.metabolic_difference, 15.0 / s.body_mass, 1e-12);
    EXPECT_NEAR(r.dissimilarity, 15.0 / s.body_mass, 1e-12);
    EXPECT_NEAR(r.mse, 0.0, 1e-20);
    /* trunk velocity: +0.2 m/s forward → 0.04 (m/s)² */
    Trajectory v = h;
    v.trunk_velocity.values.col(0).array() += 0.2;
    r = compare_to_reference(ref, v, a);
    EXPECT_NEAR(r.trunk_velocity_mse, 0.04, 1e-12);
    EXPECT_NEAR(r.dissimilarity, 0.04, 1e-12);
    /* GRF: +0.3 BW horizontal on the right foot (events unchanged) → 0.09 BW² */
    Trajectory g = h;
    g.grf_r.values.col(0).array() += 0.3 * bw;
    r = compare_to_reference(ref, g, a);
    EXPECT_NEAR(r.grf_mse, 0.09, 1e-12);
    EXPECT_NEAR(r.dissimilarity, 0.09, 1e-12);
    EXPECT_EQ(r.grf_units, "BW2");
    /* a speed offset on one qdot feature: only the standardised term, (c/σ)² */
    Trajectory u = h;
    u.qdot.values.col(4).array() += 0.5;  // knee_angle_r speed: full feature 8 + 4 = 12
    r = compare_to_reference(ref, u, a);
    EXPECT_NEAR(r.mse, 0.0, 1e-20);
    EXPECT_NEAR(r.standardised_mse, 0.25 / (ref.full_stats.sd[12] * ref.full_stats.sd[12]), 1e-9);
    EXPECT_NEAR(r.dissimilarity, r.standardised_mse, 1e-12);
  }
}

TEST(Comparison, GrfNormalisationAlternatives) {
  const WalkerSpec s;
  const Trajectory h = make_walker(s);
  Trajectory g = h;
  g.grf_r.values.col(0).array() += 50.0;  // N
  ComparisonOptions o = options_for(s);
  o.grf_normalisation = GrfNormalisation::kNewton;
  Comparison r = compare_to_reference(make_reference({h}, o), g, Alignment::kTime);
  EXPECT_NEAR(r.grf_mse, 2500.0, 1e-9);
  EXPECT_EQ(r.grf_units, "N2");
  o.grf_normalisation = GrfNormalisation::kStandardised;
  const Reference ref = make_reference({h}, o);
  r = compare_to_reference(ref, g, Alignment::kTime);
  EXPECT_NEAR(r.grf_mse, 2500.0 / (ref.contact_stats.sd[0] * ref.contact_stats.sd[0]), 1e-9);
  EXPECT_EQ(r.grf_units, "1");
}

TEST(Comparison, ReferenceIsTheHealthyMean) {
  /* two healthy episodes offset by ±c: their mean is the unshifted walker */
  const WalkerSpec s;
  const Trajectory h = make_walker(s);
  const double c = 0.05;
  const Reference ref = make_reference({offset_angles(h, c), offset_angles(h, -c)}, options_for(s));
  for (Alignment a : {Alignment::kTime, Alignment::kGaitCycle}) {
    const Comparison r = compare_to_reference(ref, h, a);
    EXPECT_NEAR(r.mse, 0.0, 1e-20) << to_string(a);
  }
  /* DTW compares with each healthy episode in turn (7c² each unwarped); the warp minimises the
     z-scored cost, which can only fall below the unwarped one, while the joint MSE along the warp
     stays near 7c² */
  const Comparison d = compare_to_reference(ref, h, Alignment::kDtw);
  const Comparison unwarped = compare_to_reference(ref, offset_angles(h, c), Alignment::kTime);
  EXPECT_LE(d.standardised_mse,
            unwarped.standardised_mse + 1e-12);  // the same ∓c differences, unwarped
  EXPECT_NEAR(d.mse, 7 * c * c, 0.2 * 7 * c * c);
}

/* `t` with every block held at its first (at_start) or last row for `extra` more samples */
Trajectory pad(const Trajectory& t, Eigen::Index extra, bool at_start, double dt) {
  Trajectory x = t;
  for (auto [name, member] : kTrajectoryBlocks) {
    Block& b = x.*member;
    if (b.empty()) continue;
    const RowMatrix v = b.values;
    b.values.resize(v.rows() + extra, v.cols());
    if (at_start) {
      b.values.topRows(extra).rowwise() = v.row(0);
      b.values.bottomRows(v.rows()) = v;
    } else {
      b.values.topRows(v.rows()) = v;
      b.values.bottomRows(extra).rowwise() = v.row(v.rows() - 1);
    }
  }
  const Eigen::Index n = t.samples() + extra;
  x.time = Eigen::VectorXd::LinSpaced(n, 0.0, dt * static_cast<double>(n - 1));
  return x;
}

TEST(Comparison, DelayedRolloutIsZeroOnlyUnderDtw) {
  /* the same walker whose every signal starts 0.1 s later (held at its first sample meanwhile),
     against a healthy episode of the same length (held at its last sample at the end) */
  WalkerSpec s;
  const Trajectory h = make_walker(s);
  const Trajectory x = pad(h, 20, true, s.dt), y = pad(h, 20, false, s.dt);
  ASSERT_EQ(validate(x), std::nullopt);
  ASSERT_EQ(validate(y), std::nullopt);
  const Reference ref = make_reference({y}, options_for(s));
  const Comparison d = compare_to_reference(ref, x, Alignment::kDtw);
  EXPECT_NEAR(d.mse, 0.0, 1e-20);
  EXPECT_NEAR(d.standardised_mse, 0.0, 1e-20);
  EXPECT_NEAR(d.trunk_velocity_mse, 0.0, 1e-20);
  EXPECT_GT(d.pairs, static_cast<double>(x.samples()));
  EXPECT_GT(compare_to_reference(ref, x, Alignment::kTime).mse, 0.01);
}

TEST(Comparison, DtwUsesTheCommonTimeWindow) {
  /* a rollout that goes on twice as long as the healthy episode: its surplus is not compared */
  WalkerSpec s, longer = s;
  longer.duration = 2 * s.duration;
  const Reference ref = make_reference({make_walker(s)}, options_for(s));
  const Comparison d = compare_to_reference(ref, make_walker(longer), Alignment::kDtw);
  EXPECT_NEAR(d.mse, 0.0, 1e-20);
  EXPECT_NEAR(d.pairs, static_cast<double>(make_walker(s).samples()), 1e-9);
}

TEST(Comparison, PhaseShiftedRolloutIsZeroPerGaitCycle) {
  /* a rollout that starts 0.4 s later in its gait: time-aligned it differs, per gait cycle it does
   * not */
  const WalkerSpec s;
  WalkerSpec late = s;
  late.t_strike = s.t_strike + 0.4;
  const Reference ref = make_reference({make_walker(s)}, options_for(s));
  const Trajectory x = make_walker(late);
  const Comparison cyc = compare_to_reference(ref, x, Alignment::kGaitCycle);
  const Comparison tim = compare_to_reference(ref, x, Alignment::kTime);
  ASSERT_TRUE(cyc.valid);
  EXPECT_GE(cyc.strides, 4);
  EXPECT_LT(cyc.mse, 1e-6);
  EXPECT_LT(cyc.grf_mse, 1e-3);
  EXPECT_GT(tim.mse, 0.1);
}

TEST(Comparison, TimeWindowAndInvalidResults) {
  const WalkerSpec s;
  const Trajectory h = make_walker(s);
  const Reference ref = make_reference({h}, options_for(s));
  /* a rollout that fell after 1 s: compared over its 1 s only (201 samples), no complete stride */
  WalkerSpec shortspec = s;
  shortspec.duration = 1.0;
  const Trajectory shorter = make_walker(shortspec);
  const Comparison t = compare_to_reference(ref, shorter, Alignment::kTime);
  ASSERT_TRUE(t.valid);
  EXPECT_EQ(t.pairs, 201);
  EXPECT_NEAR(t.mse, 0.0, 1e-20);
  /* no complete stride: its rows are compared with the mean cycle tiled at the healthy stride duration, never
   * left out (weight: 1 s of rows = 1 s / T strides of cycle_points) */
  const Comparison c = compare_to_reference(ref, shorter, Alignment::kGaitCycle);
  ASSERT_TRUE(c.valid);
  EXPECT_EQ(c.strides, 0);
  EXPECT_NEAR(c.pairs, 101 * 201 * s.dt / ref.stride_duration, 1e-6);
  EXPECT_GT(c.mse, 0.01);  // its phase at the start is not the cycle's 0 %
  /* an episode with no sample after skip_initial cannot be compared: invalid, left out of the mean and counted */
  ComparisonOptions skip = options_for(s);
  skip.skip_initial = 2.0;
  const Reference ref2 = make_reference({h}, skip);
  const Comparison e = compare_to_reference(ref2, shorter, Alignment::kGaitCycle);
  EXPECT_FALSE(e.valid);
  EXPECT_TRUE(std::isnan(e.mse));
  EXPECT_TRUE(std::isnan(e.dissimilarity));
  /* mean ± SD over rollouts leaves the invalid one out and counts it */
  const ConditionComparison cond = compare_condition(
      ref2, {offset_angles(h, 0.1), offset_angles(h, 0.2), shorter}, Alignment::kGaitCycle);
  ASSERT_EQ(cond.rollouts.size(), 3u);
  ASSERT_EQ(cond.summary[0].name, "mse");
  EXPECT_EQ(cond.summary[0].units, "rad2");
  EXPECT_EQ(cond.summary[0].stat.n, 2);
  EXPECT_EQ(cond.summary[0].stat.missing, 1);
  EXPECT_NEAR(cond.summary[0].stat.mean, 7 * (0.01 + 0.04) / 2, 1e-12);
  EXPECT_NEAR(cond.summary[0].stat.sd, 7 * (0.04 - 0.01) / std::sqrt(2.0), 1e-12);
  EXPECT_EQ(cond.summary[1].name, "mae");
  EXPECT_NEAR(cond.summary[1].stat.mean, 7 * 0.15, 1e-12);
}

/* the walker truncated at `t_fall` (what a fall leaves), marked as fallen */
Trajectory fallen_at(const WalkerSpec& s, double t_fall, double offset) {
  WalkerSpec f = s;
  f.duration = t_fall;
  Trajectory t = offset_angles(make_walker(f), offset);
  t.fell = true;
  t.duration = t_fall;
  return t;
}

TEST(Comparison, FallHeldToTheWindowScoresWorseThanWalkingOnInEveryAlignment) {
  const WalkerSpec s;
  ComparisonOptions o = options_for(s);
  o.window = s.duration;
  o.skip_initial = 0.5;
  const Reference ref = make_reference({make_walker(s)}, o);
  ASSERT_GT(ref.stride_duration, 1.0);
  EXPECT_NEAR(ref.stride_duration, s.period, 1e-2);
  const Trajectory walking = offset_angles(make_walker(s), 0.05);  // a little off the healthy gait
  for (double t_fall : {0.3, 1.7, 3.9}) {  // before skip_initial, after one stride, late
    const Trajectory fell = fallen_at(s, t_fall, 0.05);
    for (Alignment a : kAllAlignments) {
      const Comparison w = compare_to_reference(ref, walking, a);
      const Comparison f = compare_to_reference(ref, fell, a);
      ASSERT_TRUE(w.valid) << to_string(a);
      ASSERT_TRUE(f.valid) << to_string(a) << " fall at " << t_fall;  // never dropped
      EXPECT_GT(f.mse, w.mse) << to_string(a) << " fall at " << t_fall;
      EXPECT_GT(f.mae, w.mae) << to_string(a) << " fall at " << t_fall;
      EXPECT_GT(f.dissimilarity, w.dissimilarity) << to_string(a) << " fall at " << t_fall;
      EXPECT_NEAR(f.held_time, s.duration - std::max(t_fall, o.skip_initial), 0.01) << to_string(a);
      EXPECT_EQ(w.held_time, 0.0);
    }
    /* time alignment compares every rollout over the same window */
    EXPECT_NEAR(compare_to_reference(ref, fell, Alignment::kTime).pairs,
                compare_to_reference(ref, walking, Alignment::kTime).pairs, 1.0);
  }
  /* the earlier the fall, the worse (time alignment: more of the window held) */
  const double early = compare_to_reference(ref, fallen_at(s, 1.7, 0.05), Alignment::kTime).mse;
  const double late = compare_to_reference(ref, fallen_at(s, 3.9, 0.05), Alignment::kTime).mse;
  EXPECT_GT(early, late);
}

TEST(Comparison, WindowCutsLongerEpisodesAndHoldsTheLastSample) {
  /* an episode longer than the window is compared only up to it; a held episode's held rows equal its
   * last recorded sample, so a rollout that stops exactly in the healthy pose at rest would score the
   * difference of that pose from the gait */
  WalkerSpec s, longer = s;
  longer.duration = 2 * s.duration;
  ComparisonOptions o = options_for(s);
  o.window = s.duration;
  const Reference ref = make_reference({make_walker(s)}, o);
  const Comparison c = compare_to_reference(ref, make_walker(longer), Alignment::kTime);
  EXPECT_NEAR(c.mse, 0.0, 1e-20);
  EXPECT_NEAR(c.pairs, static_cast<double>(make_walker(s).samples()), 1.0);
  EXPECT_EQ(c.held_time, 0.0);
  /* a condition's summary has no missing rollout when one falls */
  const ConditionComparison cond =
      compare_condition(ref, {make_walker(s), fallen_at(s, 0.2, 0.0)}, Alignment::kGaitCycle);
  EXPECT_EQ(cond.summary[0].stat.n, 2);
  EXPECT_EQ(cond.summary[0].stat.missing, 0);
}

TEST(Comparison, SkipInitialDropsTheStart) {
  const WalkerSpec s;
  const Trajectory h = make_walker(s);
  Trajectory x = h;
  x.q.values.topRows(100).array() += 1.0;  // the first 0.5 s differ
  ComparisonOptions o = options_for(s);
  EXPECT_GT(compare_to_reference(make_reference({h}, o), x, Alignment::kTime).mse, 0.1);
  o.skip_initial = 0.5;
  EXPECT_NEAR(compare_to_reference(make_reference({h}, o), x, Alignment::kTime).mse, 0.0, 1e-20);
}

TEST(Comparison, BadInputIsReported) {
  const WalkerSpec s;
  const Trajectory h = make_walker(s);
  ComparisonOptions o;  // body_mass missing
  EXPECT_THROW((void)make_reference({h}, o), InputError);
  EXPECT_THROW((void)make_reference({}, options_for(s)), InputError);
  Trajectory no_power = h;
  no_power.metabolic_power = Block{};
  EXPECT_THROW((void)make_reference({no_power}, options_for(s)), InputError);
}

TEST(Comparison, MetabolicCostIsTheTimeAverage) {
  /* total power ramps linearly 200 → 400 W: average 300 W → 4 W/kg at 75 kg */
  const WalkerSpec s;
  Trajectory h = make_walker(s);
  const double T = h.time[h.samples() - 1];
  for (Eigen::Index k = 0; k < h.samples(); ++k)
    h.metabolic_power.values(k, 1) = 200 + 200 * h.time[k] / T;
  const Reference ref = make_reference({h}, options_for(s));
  EXPECT_NEAR(ref.metabolic_cost, 300.0 / s.body_mass, 1e-9);
  /* without a "total" column, the columns are summed: 40 + 300 W */
  Trajectory w = make_walker(s);
  w.metabolic_power.columns = {"soleus_r", "gastroc_r"};
  EXPECT_NEAR(make_reference({w}, options_for(s)).metabolic_cost, 340.0 / s.body_mass, 1e-9);
  EXPECT_NEAR(integrate_linear(h.time, h.metabolic_power.values.col(1), 0.0, T), 300.0 * T, 1e-6);
}

}  // namespace
}  // namespace exo::metrics
