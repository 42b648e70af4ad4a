// The verdict under Table 1 on the non-learning baseline: does the trained policy's corrected gait beat pd_tracking
// on Table 1's own figures (issue 26: "if GAIL does not beat this baseline, the report must say so").
#include <cmath>
#include <string>
#include <vector>

#include "report/text.h"

namespace exo::report {

std::string baseline_verdict(const Node& metrics) {
  const std::string alignment = alignment_of(metrics);
  const Node* corrected = metrics.find_path("comparison." + alignment + ".corrected");
  const Node* baseline = metrics.find_path("comparison." + alignment + ".pd_tracking");
  if (corrected == nullptr || baseline == nullptr) return "";
  std::vector<std::string> wins, losses;
  std::string figures;
  for (const char* m : {"mse", "dissimilarity"}) {
    const double c = summary_at(corrected, m).mean, b = summary_at(baseline, m).mean;
    figures += std::string(figures.empty() ? "" : "; ") + (std::string(m) == "mse" ? "MSE " : "dissimilarity ") +
               fmt(c) + " against " + fmt(b);
    if (!std::isfinite(c) || !std::isfinite(b)) continue;
    (c < b ? wins : losses).push_back(std::string(m) == "mse" ? "MSE" : "dissimilarity");
  }
  const double fc = number_at(&metrics, "falls.corrected.falls"), fb = number_at(&metrics, "falls.pd_tracking.falls");
  const double n = number_at(&metrics, "falls.corrected.rollouts");
  figures += "; falls " + fmt(fc, "%g") + "/" + fmt(n, "%g") + " against " + fmt(fb, "%g") + "/" + fmt(n, "%g");
  std::string verdict;
  if (losses.empty() && !wins.empty())
    verdict = "The trained policy beats the baseline on both";
  else if (wins.empty() && !losses.empty())
    verdict = "The trained policy does NOT beat the non-learning baseline: it is worse on both";
  else if (!wins.empty())
    verdict = "The trained policy does NOT beat the non-learning baseline on " + losses.front() +
              " (it is better on " + wins.front() + ")";
  else
    verdict = "No comparison is possible (a figure is missing)";
  return "Against the non-learning baseline pd_tracking (" + alignment + " alignment, corrected against "
         "pd_tracking, mean over rollouts): " + figures + ". " + verdict + ".";
}

}  // namespace exo::report
