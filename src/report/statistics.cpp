#include "report/statistics.h"

#include <algorithm>

#include "core/error.h"

namespace exo::report {

double interquartile_mean(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }),
               values.end());
  if (values.empty()) return NAN;
  std::sort(values.begin(), values.end());
  const std::size_t cut = values.size() / 4;
  double sum = 0;
  for (std::size_t i = cut; i < values.size() - cut; ++i) sum += values[i];
  return sum / static_cast<double>(values.size() - 2 * cut);
}

double interquartile_mean(const ScoreMatrix& scores) {
  std::vector<double> all;
  for (const auto& run : scores) all.insert(all.end(), run.begin(), run.end());
  return interquartile_mean(std::move(all));
}

double quantile_sorted(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return NAN;
  const double pos = std::clamp(q, 0.0, 1.0) * static_cast<double>(sorted.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  if (i + 1 >= sorted.size()) return sorted.back();
  return sorted[i] + (pos - static_cast<double>(i)) * (sorted[i + 1] - sorted[i]);
}

double probability_of_improvement(const ScoreMatrix& x, const ScoreMatrix& y) {
  if (x.empty() || y.empty()) return NAN;
  const std::size_t tasks = x.front().size();
  for (const auto* m : {&x, &y})
    for (const auto& run : *m)
      EXO_DEMAND(run.size() == tasks, "probability_of_improvement: every run needs the same tasks");
  double sum = 0;
  int counted = 0;
  for (std::size_t t = 0; t < tasks; ++t) {
    double wins = 0;
    int pairs = 0;
    for (const auto& a : x)
      for (const auto& b : y) {
        if (!std::isfinite(a[t]) || !std::isfinite(b[t])) continue;
        wins += a[t] < b[t] ? 1.0 : a[t] == b[t] ? 0.5 : 0.0;
        ++pairs;
      }
    if (pairs > 0) sum += wins / pairs, ++counted;
  }
  return counted > 0 ? sum / counted : NAN;
}

Interval stratified_bootstrap(const std::vector<const ScoreMatrix*>& samples,
                              const std::function<double(const std::vector<ScoreMatrix>&)>& statistic, int reps,
                              double confidence, Rng& rng) {
  EXO_DEMAND(reps >= 1 && confidence > 0 && confidence < 1, "stratified_bootstrap: reps >= 1, confidence in (0, 1)");
  std::vector<double> stats;
  stats.reserve(static_cast<std::size_t>(reps));
  std::vector<ScoreMatrix> resample(samples.size());
  for (int r = 0; r < reps; ++r) {
    for (std::size_t s = 0; s < samples.size(); ++s) {
      const ScoreMatrix& m = *samples[s];
      const std::size_t runs = m.size(), tasks = runs ? m.front().size() : 0;
      resample[s].assign(runs, std::vector<double>(tasks));
      /* task by task, then run by run: the draw order is part of the result */
      for (std::size_t t = 0; t < tasks; ++t)
        for (std::size_t i = 0; i < runs; ++i) resample[s][i][t] = m[rng.below(runs)][t];
    }
    const double v = statistic(resample);
    if (std::isfinite(v)) stats.push_back(v);
  }
  std::sort(stats.begin(), stats.end());
  return {quantile_sorted(stats, (1 - confidence) / 2), quantile_sorted(stats, (1 + confidence) / 2)};
}

}  // namespace exo::report
