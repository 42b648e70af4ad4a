// A Simbody-free front end to SimTKmath's CMA-ES (SimTK::Optimizer with OptimizerAlgorithm::CMAES,
// Hansen's c-cmaes): a derivative-free, bounded global search used to seed the reflex-gain tuner
// (src/tune). The population is evaluated on `threads` threads; with a fixed seed the result is
// identical for any thread count as long as the objective is a pure function of its argument. Known
// side effect of Debian's Simbody 3.7: c-cmaes writes its resolved settings to `actparcmaes.par` in
// the current directory on every call (SimTK passes "none" as the parameter file, which c-cmaes
// resets before the gate that should skip the write); CmaesOptions::working_dir puts it elsewhere
// without changing the process's working directory.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace exo::sim {

/// Options of minimize_cmaes (c-cmaes defaults where not set).
struct CmaesOptions {
  std::vector<double>
      sigma;  ///< initial standard deviation per parameter (same units as x); required.
  std::uint64_t seed =
      1;  ///< random seed (c-cmaes takes 31 bits; 0 is mapped to 1: never the clock).
  int max_evaluations = 1000;  ///< stop after this many objective evaluations (stopMaxFunEvals).
  int population = 0;          ///< λ; 0: c-cmaes default 4 + ⌊3 ln n⌋.
  int threads = 1;             ///< objective evaluations in parallel (c-cmaes "multithreading").
  /// The working directory of the optimizer, where c-cmaes writes actparcmaes.par (an existing
  /// folder); empty: the current directory. The optimizer then runs on a thread of its own with
  /// its own working directory (Linux unshare(CLONE_FS)), inherited by the threads it starts: the
  /// process's working directory, and other threads', stay as they are.
  std::string working_dir;
};

/// Result of minimize_cmaes.
struct CmaesResult {
  std::vector<double> x;  ///< best parameters found (within the bounds).
  double f = 0;           ///< objective at x.
  int evaluations = 0;    ///< objective evaluations made.
};

/// Minimises `objective` over the box [lower, upper] from `x0` (Hansen's CMA-ES as shipped in
/// SimTKmath). A non-finite objective value counts as +1e30. The objective is called concurrently
/// when options.threads > 1. actparcmaes.par is removed again after the call unless it was there
/// before. Throws InputError for inconsistent sizes, x0 outside the bounds, a non-positive sigma or
/// a working_dir that cannot be entered, std::runtime_error when the optimizer thread cannot have
/// a working directory of its own.
CmaesResult minimize_cmaes(const std::function<double(std::span<const double>)>& objective,
                           const std::vector<double>& x0, const std::vector<double>& lower,
                           const std::vector<double>& upper, const CmaesOptions& options);

}  // namespace exo::sim
