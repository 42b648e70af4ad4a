// Reflex-gain tuning (issue 4): the GH2010 parameters are fit on closed-loop rollouts (src/gait) to
// SCONE's gait measures plus a target-speed term. An optional derivative-free CMA-ES search
// (sim::minimize_cmaes) seeds a bounded Ceres trust-region solve on the residuals, whose Jacobian
// comes from central differences with a relative step (the simulation's cost is noisy at small
// steps). All candidate simulations of a Jacobian or a CMA-ES generation run on `threads` threads,
// each a pure function of its parameters: the same options give bit-identical results for a fixed
// thread count (and for any thread count).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "control/gh2010.h"
#include "gait/closed_loop.h"
#include "gait/measures.h"
#include "sim/sim.h"

namespace exo::tune {

/// One evaluated parameter point.
struct Evaluation {
  gait::ObjectiveTerms terms;                   ///< weighted measures and their total.
  sim::SimStatus status = sim::SimStatus::kOk;  ///< how the rollout ended.
  double end_time = 0;                          ///< simulated time [s].
  double average_speed = 0;                     ///< COM speed over the whole episode [m/s].
};

/// Progress of a tuning run (for callbacks: no printing in the library).
struct TuneProgress {
  std::string phase;        ///< "cmaes" or "ceres".
  int evaluations = 0;      ///< rollouts so far (both phases).
  int max_evaluations = 0;  ///< planned rollouts (an estimate for Ceres).
  int iteration = 0;        ///< CMA-ES generation or Ceres iteration.
  double best_cost = 0;     ///< best total objective so far.
  double best_speed = 0;    ///< its average speed [m/s].
};

/// Options of tune_gains (Drake-style config struct with in-class defaults).
struct TuneOptions {
  gait::ObjectiveOptions objective;  ///< measures, weights, target speed (objective.max_duration is
                                     ///< set to rollout.duration).
  gait::RolloutOptions rollout;      ///< episode settings (duration: SCONE max_duration).
  std::vector<std::string> free;     ///< names of the parameters to tune; empty: all of the layout.
  /// Rollouts per evaluation: the start as given, then episodes − 1 starts perturbed by
  /// gait::draw_offsets(offset_seed + k, offset_std), k = 1..episodes − 1 — the same perturbations
  /// for every candidate (common random numbers). The objective is the mean over episodes, so
  /// gains are tuned to walk from perturbed starts too (the expert stages' offsets).
  int episodes = 1;
  double offset_std = 0;            ///< [rad | m]; 0 with episodes > 1 repeats the same start.
  std::uint64_t offset_seed = 0;    ///< see episodes.
  int threads = 1;                  ///< concurrent rollouts.
  std::uint64_t seed = 1;           ///< CMA-ES seed.
  int cmaes_evaluations = 0;        ///< CMA-ES budget in rollouts; 0: no CMA-ES seed.
  int cmaes_population = 0;         ///< λ; 0: 4 + ⌊3 ln n⌋.
  double cmaes_sigma_factor = 1.0;  ///< initial σ = this × each parameter's init_std (SCONE's std).
  int ceres_iterations = 0;         ///< Ceres trust-region iterations; 0: no Ceres solve.
  double relative_step =
      0.02;                 ///< central-difference step h = relative_step · max(|x|, min_scale).
  double min_scale = 0.05;  ///< floor of the step scale for parameters near 0.
  std::string work_dir;     ///< CMA-ES's working directory (sim::CmaesOptions::working_dir: where
                            ///< c-cmaes writes actparcmaes.par); empty: the current directory.
  std::function<void(const TuneProgress&)>
      progress;                ///< called after each generation / iteration (may be empty).
  std::function<bool()> stop;  ///< true: finish early with the best point so far.

  /// The first problem with these options, or nullopt.
  std::optional<std::string> validate() const;
};

/// A problem with the names of TuneOptions::free on a layout: the index of the first bad name and what is wrong.
struct FreeProblem {
  std::size_t index = 0;
  std::string what;  ///< "unknown controller parameter \"x\"" or "parameter \"x\" listed twice".
};
/// The first problem with `names` as the free parameters of `layout` (tune_gains throws on it), or nullopt.
std::optional<FreeProblem> check_free(const control::ParamLayout& layout, const std::vector<std::string>& names);

/// The outcome of tune_gains.
struct TuneResult {
  control::ReflexGains gains;  ///< the best gains found (all parameters; fixed ones as given).
  Evaluation initial;          ///< the starting point.
  Evaluation after_cmaes;      ///< after the CMA-ES seed (= initial without one).
  Evaluation final;            ///< the returned gains.
  int evaluations = 0;         ///< rollouts in total.
  int cmaes_evaluations = 0;   ///< of which CMA-ES.
  bool ceres_ran = false;      ///< whether a Ceres solve ran.
  bool ceres_usable = false;   ///< Ceres Summary::IsSolutionUsable() (true when Ceres did not run).
  int ceres_iterations = 0;    ///< iterations Ceres reports.
  std::string ceres_report;    ///< Ceres Summary::FullReport() (empty when Ceres did not run).
  std::string ceres_brief;     ///< Ceres Summary::BriefReport().
  bool stopped = false;        ///< the stop callback ended the run early.
};

/// Evaluates one parameter vector: options.episodes rollouts and their objective (terms averaged
/// over episodes; status, end time: of the first episode that ends earliest, or the first).
Evaluation evaluate_gains(const sim::Model& model, const control::ControllerSpec& controller,
                          const control::ReflexGains& gains, const model::InitialState& init,
                          const TuneOptions& options);

/// The start offsets of objective episode k: none for k = 0, gait::draw_offsets(offset_seed + k, offset_std)
/// for k ≥ 1 (the same for every candidate and for the verification).
std::array<double, sim::kNumCoords> episode_start_offsets(const TuneOptions& options, int k);

/// The verification of tuned gains: they must walk `duration` without falling, from the start and from each
/// perturbed start of the objective (episode_start_offsets, k < options.episodes).
struct Verification {
  gait::RolloutResult rollout;  ///< the first failing rollout, else the unperturbed one.
  int episode = 0;              ///< its start (0: unperturbed).
  double speed = 0;             ///< its average speed after the first 2 s [m/s] (gait::compute_average_speed).
};
Verification verify_gains(const sim::Model& model, const control::ControllerSpec& controller,
                          const control::ReflexGains& gains, const model::InitialState& init,
                          const TuneOptions& options, double duration);

/// Tunes `initial` (within the layout's bounds; throws InputError for an unknown free name or
/// invalid options).
TuneResult tune_gains(const sim::Model& model, const control::ControllerSpec& controller,
                      const control::ReflexGains& initial, const model::InitialState& init,
                      const TuneOptions& options);

/// Evaluates `points` (each a full gains vector) on `threads` threads, results in input order
/// (deterministic).
std::vector<Evaluation> evaluate_many(const sim::Model& model,
                                      const control::ControllerSpec& controller,
                                      const std::vector<control::ReflexGains>& points,
                                      const model::InitialState& init, const TuneOptions& options);

}  // namespace exo::tune
