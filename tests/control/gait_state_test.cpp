#include "control/gait_state.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace exo::control {
namespace {

using S = GaitState;
constexpr double kThr = 0.2; /* stance_load_threshold [BW] */

/* one update with scripted loads and sagittal positions; returns the new states */
std::array<S, 2> step(std::array<S, 2> states, double load_r, double pos_r, double load_l,
                      double pos_l, const GaitStateOptions& opt = {}) {
  update_gait_states(opt, kThr, {LegGaitInput{load_r, pos_r}, LegGaitInput{load_l, pos_l}}, states);
  return states;
}

TEST(GaitState, InitialisesFromUnknown) {
  /* loaded, other unloaded, foot ahead of pelvis -> EarlyStance; behind -> LateStance */
  EXPECT_EQ(step({S::kUnknown, S::kUnknown}, 0.8, 0.1, 0.0, -0.2)[0], S::kEarlyStance);
  EXPECT_EQ(step({S::kUnknown, S::kUnknown}, 0.8, -0.1, 0.0, 0.2)[0], S::kLateStance);
  /* unloaded: ahead -> Landing, behind -> Swing */
  EXPECT_EQ(step({S::kUnknown, S::kUnknown}, 0.8, 0.1, 0.0, -0.2)[1], S::kSwing);
  EXPECT_EQ(step({S::kUnknown, S::kUnknown}, 0.8, -0.1, 0.0, 0.2)[1], S::kLanding);
  /* both loaded: the trailing foot is in Liftoff, the leading one in EarlyStance */
  auto both = step({S::kUnknown, S::kUnknown}, 0.5, -0.15, 0.5, 0.2);
  EXPECT_EQ(both[0], S::kLiftoff);
  EXPECT_EQ(both[1], S::kEarlyStance);
  /* exactly at the threshold is not loaded (load > threshold) */
  EXPECT_EQ(step({S::kUnknown, S::kUnknown}, kThr, 0.1, 0.0, -0.1)[0], S::kLanding);
}

TEST(GaitState, EarlyStanceTransitions) {
  /* stays while the foot is ahead of the pelvis and the other leg is unloaded */
  EXPECT_EQ(step({S::kEarlyStance, S::kSwing}, 1.0, 0.05, 0.0, -0.3)[0], S::kEarlyStance);
  /* foot passes behind the pelvis -> LateStance */
  EXPECT_EQ(step({S::kEarlyStance, S::kSwing}, 1.0, -0.01, 0.0, -0.3)[0], S::kLateStance);
  /* other leg loaded and ahead -> Liftoff (takes precedence over LateStance) */
  EXPECT_EQ(step({S::kEarlyStance, S::kSwing}, 1.0, -0.01, 0.3, 0.3)[0], S::kLiftoff);
  /* other leg loaded but behind -> no Liftoff */
  EXPECT_EQ(step({S::kEarlyStance, S::kLiftoff}, 1.0, 0.1, 0.3, -0.3)[0], S::kEarlyStance);
}

TEST(GaitState, LateStanceTransitions) {
  EXPECT_EQ(step({S::kLateStance, S::kSwing}, 1.0, -0.2, 0.1, 0.3)[0], S::kLateStance);
  EXPECT_EQ(step({S::kLateStance, S::kSwing}, 1.0, -0.2, 0.25, 0.3)[0], S::kLiftoff);
  /* liftoff_threshold: position far enough behind the pelvis also ends stance */
  GaitStateOptions opt;
  opt.liftoff_threshold = -0.3;
  opt.leg_length = 0.9; /* -0.27 m */
  EXPECT_EQ(step({S::kLateStance, S::kSwing}, 1.0, -0.26, 0.0, 0.3, opt)[0], S::kLateStance);
  EXPECT_EQ(step({S::kLateStance, S::kSwing}, 1.0, -0.28, 0.0, 0.3, opt)[0], S::kLiftoff);
  /* the default liftoff_threshold (-1 · leg length) never triggers at walking positions */
  EXPECT_EQ(step({S::kLateStance, S::kSwing}, 1.0, -0.6, 0.0, 0.3)[0], S::kLateStance);
}

TEST(GaitState, LiftoffToSwingOnUnloading) {
  EXPECT_EQ(step({S::kLiftoff, S::kEarlyStance}, 0.21, -0.3, 0.8, 0.2)[0], S::kLiftoff);
  EXPECT_EQ(step({S::kLiftoff, S::kEarlyStance}, 0.2, -0.3, 0.8, 0.2)[0],
            S::kSwing); /* load <= threshold */
  /* a separate swing threshold */
  GaitStateOptions opt;
  opt.swing_load_threshold = 0.05;
  EXPECT_EQ(step({S::kLiftoff, S::kEarlyStance}, 0.1, -0.3, 0.8, 0.2, opt)[0], S::kLiftoff);
  EXPECT_EQ(step({S::kLiftoff, S::kEarlyStance}, 0.05, -0.3, 0.8, 0.2, opt)[0], S::kSwing);
}

TEST(GaitState, SwingTransitions) {
  /* unloaded and behind the pelvis: stays */
  EXPECT_EQ(step({S::kSwing, S::kLateStance}, 0.0, -0.1, 1.0, -0.05)[0], S::kSwing);
  /* unloaded, ahead of the pelvis -> Landing */
  EXPECT_EQ(step({S::kSwing, S::kLateStance}, 0.0, 0.05, 1.0, -0.05)[0], S::kLanding);
  /* loaded and ahead of the other foot -> EarlyStance directly */
  EXPECT_EQ(step({S::kSwing, S::kLateStance}, 0.5, 0.05, 1.0, -0.05)[0], S::kEarlyStance);
  /* loaded but behind the other foot (e.g. scuffing during swing): stays in Swing */
  EXPECT_EQ(step({S::kSwing, S::kEarlyStance}, 0.5, -0.2, 1.0, 0.1)[0], S::kSwing);
  /* landing_threshold scales with leg length */
  GaitStateOptions opt;
  opt.landing_threshold = 0.1;
  EXPECT_EQ(step({S::kSwing, S::kLateStance}, 0.0, 0.05, 1.0, -0.05, opt)[0], S::kSwing);
  EXPECT_EQ(step({S::kSwing, S::kLateStance}, 0.0, 0.15, 1.0, -0.05, opt)[0], S::kLanding);
}

TEST(GaitState, LandingToEarlyStanceOnLoad) {
  EXPECT_EQ(step({S::kLanding, S::kLateStance}, 0.1, 0.2, 1.0, -0.1)[0], S::kLanding);
  /* Landing -> EarlyStance needs only the load (no position condition) */
  EXPECT_EQ(step({S::kLanding, S::kLateStance}, 0.3, -0.2, 1.0, 0.1)[0], S::kEarlyStance);
}

TEST(GaitState, ScriptedGaitCycle) {
  /* right leg through a stride, left half a cycle later (loads [BW], positions [m]) */
  struct Row {
    double lr, pr, ll, pl;
    S sr, sl;
  };
  const Row script[] = {
      {1.0, 0.20, 0.0, -0.30, S::kEarlyStance, S::kSwing}, /* right heel strike, left in swing */
      {1.0, 0.05, 0.0, -0.10, S::kEarlyStance, S::kSwing}, /* */
      {1.0, -0.05, 0.0, 0.05, S::kLateStance,
       S::kLanding}, /* right foot passes the pelvis; left reaches */
      {1.0, -0.20, 0.0, 0.20, S::kLateStance, S::kLanding},  /* */
      {0.9, -0.25, 0.3, 0.22, S::kLiftoff, S::kEarlyStance}, /* left heel strike: double support */
      {0.1, -0.30, 1.0, 0.18, S::kSwing, S::kEarlyStance},   /* right unloads */
      {0.0, -0.10, 1.0, 0.05, S::kSwing, S::kEarlyStance},   /* */
      {0.0, 0.05, 1.0, -0.05, S::kLanding, S::kLateStance},  /* */
      {0.3, 0.22, 0.9, -0.25, S::kEarlyStance, S::kLiftoff}, /* right heel strike */
      {1.0, 0.18, 0.1, -0.30, S::kEarlyStance, S::kSwing},   /* */
  };
  std::array<S, 2> st{S::kUnknown, S::kUnknown};
  int row = 0;
  for (const Row& r : script) {
    update_gait_states({}, kThr, {LegGaitInput{r.lr, r.pr}, LegGaitInput{r.ll, r.pl}}, st);
    EXPECT_EQ(st[0], r.sr) << "row " << row << " right is " << gait_state_name(st[0]);
    EXPECT_EQ(st[1], r.sl) << "row " << row << " left is " << gait_state_name(st[1]);
    ++row;
  }
}

TEST(GaitState, MirroredInputsGiveMirroredStates) {
  const double inputs[][4] = {{1.0, 0.1, 0.0, -0.2}, {0.5, -0.1, 0.5, 0.2}, {0.0, 0.3, 0.9, -0.1}};
  const S starts[] = {S::kUnknown, S::kEarlyStance, S::kLateStance,
                      S::kLiftoff, S::kSwing,       S::kLanding};
  for (const auto& in : inputs) {
    for (S a : starts) {
      for (S b : starts) {
        auto fwd = step({a, b}, in[0], in[1], in[2], in[3]);
        auto mir = step({b, a}, in[2], in[3], in[0], in[1]);
        EXPECT_EQ(fwd[0], mir[1]);
        EXPECT_EQ(fwd[1], mir[0]);
      }
    }
  }
}

TEST(GaitState, MaskPrefixesAsScone) {
  EXPECT_EQ(StateMask::parse("EarlyStance LateStance", "t").prefix(), "S00011");
  EXPECT_EQ(StateMask::parse("EarlyStance LateStance Liftoff", "t").prefix(), "S00111");
  EXPECT_EQ(StateMask::parse("Liftoff", "t").prefix(), "S00100");
  EXPECT_EQ(StateMask::parse("Swing Landing", "t").prefix(), "S11000");
  EXPECT_EQ(StateMask::parse("EarlyStance LateStance Liftoff Swing Landing", "t").prefix(),
            "S11111");
  StateMask m = StateMask::parse("Swing  Landing", "t");
  EXPECT_TRUE(m.contains(S::kSwing));
  EXPECT_TRUE(m.contains(S::kLanding));
  EXPECT_FALSE(m.contains(S::kLiftoff));
  EXPECT_FALSE(m.contains(S::kUnknown));
  EXPECT_THROW(StateMask::parse("Swing Flying", "t"), InputError);
  EXPECT_THROW(StateMask::parse("  ", "t"), InputError);
}

}  // namespace
}  // namespace exo::control
