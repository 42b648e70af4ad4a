#include "control/parameters.h"

#include <gtest/gtest.h>

#include "testing/error_of.h"

namespace exo::control {
namespace {

ParamLayout small_layout() {
  ParamLayout l;
  l.params.push_back({"stance_load_threshold", 0.2, 0.01, 0.001, 1.0, ParamRole::kController, ""});
  l.params.push_back({"S00011.vasti.KF", 1.15, 0.0575, -10, 10, ParamRole::kController, ""});
  l.params.push_back(
      {"knee_angle_r.offset", 0.0, 0.01, -0.5, 0.5, ParamRole::kInitialOffset, "knee_angle_r"});
  return l;
}

using exo::testing::error_of;

TEST(Parameters, FindsByName) {
  ParamLayout l = small_layout();
  EXPECT_EQ(l.find("S00011.vasti.KF"), std::optional<std::size_t>(1));
  EXPECT_FALSE(l.find("S00011.vasti.KL").has_value());
  EXPECT_EQ(l.index("knee_angle_r.offset"), 2u);
}

TEST(Parameters, InitialGainsAreTheMeans) {
  ReflexGains g = make_initial_gains(small_layout());
  EXPECT_EQ(g.values, (std::vector<double>{0.2, 1.15, 0.0}));
}

TEST(Parameters, MakesGainsInLayoutOrderWhateverTheInputOrder) {
  ParamLayout l = small_layout();
  std::vector<ParamValue> v = {{"knee_angle_r.offset", 0.03, {"p.par", 3, 1}},
                               {"stance_load_threshold", 0.25, {"p.par", 1, 1}},
                               {"S00011.vasti.KF", 0.9, {"p.par", 2, 1}}};
  ReflexGains g = make_gains(l, v, "p.par");
  EXPECT_EQ(g.values, (std::vector<double>{0.25, 0.9, 0.03}));
  EXPECT_TRUE(gains_within_bounds(l, g));
  g.values[1] = 11.0;
  EXPECT_FALSE(gains_within_bounds(l, g));
}

TEST(Parameters, UnknownNameNamesFileLineAndName) {
  ParamLayout l = small_layout();
  std::vector<ParamValue> v = {{"stance_load_threshold", 0.25, {"p.par", 1, 1}},
                               {"S00011.vasti.KX", 0.9, {"p.par", 2, 1}}};
  std::string e = error_of([&] { make_gains(l, v, "p.par"); });
  EXPECT_EQ(e.rfind("p.par:2:1: S00011.vasti.KX: unknown parameter", 0), 0u) << e;
}

TEST(Parameters, MissingNamesAreListed) {
  ParamLayout l = small_layout();
  std::vector<ParamValue> v = {{"S00011.vasti.KF", 0.9, {"p.par", 1, 1}}};
  EXPECT_EQ(error_of([&] { make_gains(l, v, "p.par"); }),
            "p.par: missing 2 of 3 controller parameters: "
            "stance_load_threshold, knee_angle_r.offset");
}

TEST(Parameters, RepeatedAndOutOfBoundsValuesAreErrors) {
  ParamLayout l = small_layout();
  std::vector<ParamValue> twice = {{"stance_load_threshold", 0.25, {"p.par", 1, 1}},
                                   {"stance_load_threshold", 0.3, {"p.par", 4, 1}}};
  EXPECT_EQ(error_of([&] { make_gains(l, twice, "p.par"); }),
            "p.par:4:1: stance_load_threshold: parameter given twice (first at "
            "p.par:1:1)");
  std::vector<ParamValue> out = {{"stance_load_threshold", 1.5, {"p.par", 1, 1}}};
  EXPECT_EQ(error_of([&] { make_gains(l, out, "p.par"); }),
            "p.par:1:1: stance_load_threshold: expected a value in [0.001, 1], "
            "got 1.5");
}

TEST(Parameters, NamedValuesAndOffsets) {
  ParamLayout l = small_layout();
  ReflexGains g{{0.3, -2.0, 0.04}};
  auto v = named_values(l, g);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[1].name, "S00011.vasti.KF");
  EXPECT_EQ(v[1].value, -2.0);
  /* named values map back onto the same gains */
  EXPECT_EQ(make_gains(l, v, "x").values, g.values);
  auto off = initial_state_offsets(l, g);
  ASSERT_EQ(off.size(), 1u);
  EXPECT_EQ(off[0].coordinate, "knee_angle_r");
  EXPECT_EQ(off[0].offset, 0.04);
}

}  // namespace
}  // namespace exo::control
