// The report's baseline verdict and Robustness section say what their trees hold: the verdict names the side that
// wins on each of Table 1's figures (and says plainly when the trained policy does not beat the baseline); the
// Robustness tables give every condition's falls of its rollouts, per block and per push direction.
#include <gtest/gtest.h>

#include "io/yaml.h"
#include "report/text.h"

namespace exo::report {
namespace {

Node metrics_with(double corrected_mse, double baseline_mse, double corrected_d, double baseline_d) {
  auto n = [](double x) { return std::to_string(x); };
  return io::parse_yaml(
      "{table_alignment: time, falls: {corrected: {falls: 1, rollouts: 10}, pd_tracking: {falls: 3, rollouts: 10}},"
      " comparison: {time: {corrected: {mse: {mean: " + n(corrected_mse) + "}, dissimilarity: {mean: " +
          n(corrected_d) + "}}, pd_tracking: {mse: {mean: " + n(baseline_mse) + "}, dissimilarity: {mean: " +
          n(baseline_d) + "}}}}}",
      "metrics.json");
}

TEST(BaselineVerdict, SaysPlainlyWhichSideWins) {
  const std::string win = baseline_verdict(metrics_with(0.5, 0.8, 10, 20));
  EXPECT_NE(win.find("The trained policy beats the baseline on both"), std::string::npos) << win;
  EXPECT_NE(win.find("falls 1/10 against 3/10"), std::string::npos) << win;
  const std::string lose = baseline_verdict(metrics_with(0.9, 0.8, 30, 20));
  EXPECT_NE(lose.find("does NOT beat the non-learning baseline: it is worse on both"), std::string::npos) << lose;
  const std::string mixed = baseline_verdict(metrics_with(0.5, 0.8, 30, 20));
  EXPECT_NE(mixed.find("does NOT beat the non-learning baseline on dissimilarity (it is better on MSE)"),
            std::string::npos)
      << mixed;
  EXPECT_EQ(baseline_verdict(io::parse_yaml("{table_alignment: time, comparison: {time: {}}}", "m")), "");
}

TEST(RobustnessSection, TabulatesEveryConditionsFallsBlocksAndPushes) {
  const Node m = io::parse_yaml(
      "{robustness: {episodes: 10,"
      "  long_walk: {duration: 30, block: 10, conditions: {corrected: {falls: 2, n: 10,"
      "    whole: {dissimilarity: {mean: 40, sd: 1, n: 10}},"
      "    blocks: [{from: 2, to: 10, mse: {mean: 0.5, sd: 0.1, n: 10}, gait_cycle_mse: {mean: 0.25, sd: 0.1, n: 10}},"
      "             {from: 10, to: 20, mse: {mean: 0.75, sd: 0.1, n: 10}, gait_cycle_mse: {mean: 0.3, sd: 0.1, n: 10}}]}}},"
      "  offsets: {offset_std: 0.02, conditions: {corrected: {falls: 4, mse: {mean: 1, sd: 0, n: 10}}}},"
      "  push: {fraction: 0.1, force: 73, duration: 0.2, tolerance: 0.1, conditions: {corrected: {"
      "    forward: {falls: 3, recovered: 7, recovery_time: {mean: 0.5, sd: 0.25, n: 7}},"
      "    backward: {falls: 0, recovered: 10, recovery_time: {mean: 0.375, sd: 0.125, n: 10}}}}}}}",
      "metrics.json");
  const std::string md = robustness_markdown(m);
  EXPECT_NE(md.find("| corrected | 2/10 | 0.5 ± 0.1 | 0.25 ± 0.1 | 0.75 ± 0.1 | 0.3 ± 0.1 | 40 ± 1 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("MSE 2–10 s"), std::string::npos) << md;
  EXPECT_NE(md.find("| corrected | 4/10 | 1 ± 0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| corrected | 3/10 | 7/10 | 0.5 ± 0.25 | 0/10 | 10/10 | 0.375 ± 0.12 |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("within 10 % of the pre-push speed"), std::string::npos);
  EXPECT_EQ(robustness_markdown(io::parse_yaml("{table_alignment: time}", "m")), "");
  EXPECT_NE(robustness_html(m).find("<h2>Robustness"), std::string::npos);
}

}  // namespace
}  // namespace exo::report
