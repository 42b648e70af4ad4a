// Dynamic time warping with a Sakoe–Chiba band around the (slanted) diagonal. Written here:
// Debian 12 packages no C/C++ DTW library (apt-cache search "time warping" / "dtw": nothing), and
// a banded DTW is a few dozen lines.
//
// Definition (restated in docs/metrics.md): for sequences A (n × F) and B (m × F) with the local cost
// d(i, j) = Σ_f (A_if − B_jf)² (squared Euclidean), the path runs from (0, 0) to (n−1, m−1) with
// steps (1, 0), (0, 1), (1, 1) and minimises Σ d over its cells; cell (i, j) is allowed when
// |j − i·(m−1)/(n−1)| ≤ w, with the half-width
// w = max(ceil(band_fraction · max(n, m)), min_band, ceil((m−1)/(n−1)), ceil((n−1)/(m−1)))
// samples, so that the band always connects the two corners. Metrics along a path average over
// its cells (every matched pair counts once).
#pragma once

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "core/trajectory.h"

namespace exo::metrics {

/// Band of the warping.
struct DtwOptions {
  /// Sakoe–Chiba half-width as a fraction of the longer sequence [1]. Default 10 %.
  double band_fraction = 0.1;
  int min_band = 1;  ///< smallest half-width [samples].
};

/// The optimal warping path.
struct DtwResult {
  double cost = 0;  ///< Σ d(i, j) over the path.
  /// Matched (row of A, row of B) pairs, from (0, 0) to (n−1, m−1).
  std::vector<std::pair<Eigen::Index, Eigen::Index>> path;
  int band = 0;  ///< half-width used [samples].
};

/// Banded DTW of A and B (equal column counts, ≥ 1 row each). Memory O(n · band).
DtwResult compute_dtw(const RowMatrix& a, const RowMatrix& b, const DtwOptions& options = {});

}  // namespace exo::metrics
