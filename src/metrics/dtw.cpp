#include "metrics/dtw.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace exo::metrics {

DtwResult compute_dtw(const RowMatrix& a, const RowMatrix& b, const DtwOptions& o) {
  EXO_DEMAND(a.rows() > 0 && b.rows() > 0 && a.cols() == b.cols(),
             "DTW needs non-empty sequences of equal width");
  const Eigen::Index n = a.rows(), m = b.rows();
  const double slope = n > 1 ? static_cast<double>(m - 1) / static_cast<double>(n - 1) : 0.0;
  int w =
      std::max(o.min_band,
               static_cast<int>(std::ceil(o.band_fraction * static_cast<double>(std::max(n, m)))));
  if (n > 1 && m > 1)
    w = std::max({w, static_cast<int>(std::ceil(slope)), static_cast<int>(std::ceil(1 / slope))});
  /* band rows: lo[i] .. hi[i] */
  std::vector<Eigen::Index> lo(n), hi(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double c = n > 1 ? static_cast<double>(i) * slope : 0.0;
    lo[i] = std::max<Eigen::Index>(0, static_cast<Eigen::Index>(std::floor(c - w)));
    hi[i] = std::min<Eigen::Index>(m - 1, static_cast<Eigen::Index>(std::ceil(c + w)));
  }
  if (n == 1) hi[0] = m - 1;
  lo[0] = 0;
  hi[n - 1] = m - 1;
  Eigen::Index width = 0;
  for (Eigen::Index i = 0; i < n; ++i) width = std::max(width, hi[i] - lo[i] + 1);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> acc(static_cast<std::size_t>(n * width), kInf);
  auto at = [&](Eigen::Index i, Eigen::Index j) -> double {
    if (i < 0 || j < lo[i] || j > hi[i]) return kInf;
    return acc[static_cast<std::size_t>(i * width + (j - lo[i]))];
  };
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = lo[i]; j <= hi[i]; ++j) {
      const double d = (a.row(i) - b.row(j)).squaredNorm();
      double best =
          (i == 0 && j == 0) ? 0.0 : std::min({at(i - 1, j), at(i, j - 1), at(i - 1, j - 1)});
      acc[static_cast<std::size_t>(i * width + (j - lo[i]))] = d + best;
    }
  DtwResult r;
  r.band = w;
  r.cost = at(n - 1, m - 1);
  EXO_DEMAND(std::isfinite(r.cost), "DTW band does not connect the corners");
  /* backtrack, preferring the diagonal on ties */
  Eigen::Index i = n - 1, j = m - 1;
  r.path.emplace_back(i, j);
  while (i > 0 || j > 0) {
    const double diag = at(i - 1, j - 1), up = at(i - 1, j), left = at(i, j - 1);
    if (diag <= up && diag <= left) {
      --i, --j;
    } else if (up <= left) {
      --i;
    } else {
      --j;
    }
    r.path.emplace_back(i, j);
  }
  std::reverse(r.path.begin(), r.path.end());
  return r;
}

}  // namespace exo::metrics
