// Statistics over training seeds that a reviewer accepts with 3-5 seeds (Agarwal et al. 2021, "Deep RL at the edge
// of the statistical precipice"): the interquartile mean, stratified-bootstrap percentile intervals, and the
// probability of improvement. Scores form a matrix runs × tasks: a run is one training seed, a task one evaluation
// rollout (the same evaluation seeds for every run), so a stratified resample redraws the runs of each rollout.
// Every random draw comes from the Rng passed in.
#pragma once

#include <cmath>
#include <functional>
#include <vector>

#include "core/rng.h"

namespace exo::report {

/// scores[run][task]; every run has the same tasks.
using ScoreMatrix = std::vector<std::vector<double>>;

/// A percentile interval.
struct Interval {
  double low = NAN;
  double high = NAN;
};

/// The interquartile mean of the finite values: their mean after floor(n / 4) are removed from each end of the sorted
/// values (scipy.stats.trim_mean(x, 0.25), as rliable computes the IQM). With n < 4 it is the mean. NaN when none.
double interquartile_mean(std::vector<double> values);

/// interquartile_mean of every score of the matrix.
double interquartile_mean(const ScoreMatrix& scores);

/// The q-quantile (0 ≤ q ≤ 1) of sorted values, linearly interpolated between order statistics (NumPy's default).
double quantile_sorted(const std::vector<double>& sorted, double q);

/// P(X < Y), lower being better: for each task, the fraction of (run of X, run of Y) pairs where X's score is lower,
/// a tie counting 1/2 (the Mann-Whitney U over n·m), averaged over tasks. x and y have the same tasks (their run
/// counts may differ); pairs with a non-finite score are left out. NaN when no pair is left.
double probability_of_improvement(const ScoreMatrix& x, const ScoreMatrix& y);

/// The `confidence` percentile interval of `statistic` over `reps` stratified bootstrap resamples of every matrix in
/// `samples`: each resample redraws, for every matrix and task independently, as many runs as the matrix has, with
/// replacement.
Interval stratified_bootstrap(const std::vector<const ScoreMatrix*>& samples,
                              const std::function<double(const std::vector<ScoreMatrix>&)>& statistic, int reps,
                              double confidence, Rng& rng);

}  // namespace exo::report
