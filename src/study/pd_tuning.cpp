#include "study/pd_tuning.h"

#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <stdexcept>

#include "core/error.h"
#include "core/field_io.h"
#include "core/progress.h"
#include "core/rng.h"
#include "gait/walker.h"
#include "metrics/comparison.h"
#include "sim/cmaes.h"
#include "study/evaluation.h"

namespace exo::study {

std::optional<std::string> PdTuningOptions::validate() const {
  if (kp_start > kp_max)
    return "kp_start: expected <= kp_max (" + std::to_string(kp_max) + "), got " + std::to_string(kp_start);
  if (kp_start < 1e-3 * kp_max || kd_start < 1e-3 * kd_max)
    return "kp_start: expected kp_start and kd_start >= 1e-3 of kp_max and kd_max (the search is over log10 of the "
           "gains), got " + std::to_string(kp_start) + " and " + std::to_string(kd_start);
  if (kd_start > kd_max)
    return "kd_start: expected <= kd_max (" + std::to_string(kd_max) + "), got " + std::to_string(kd_start);
  return std::nullopt;
}

PdTuningOptions make_pd_tuning_options(const Node& section) {
  PdTuningOptions o;
  read_fields(section, o);
  check_valid(section, o.validate());
  return o;
}

namespace {

/* CMA-ES searches log10 of the gains: scale-free over three decades, and a joint whose tracking only harms can go
   to the lower bound, 1e-3 of its maximum (the zero-gain candidate is evaluated apart) */
control::PdGains gains_of(std::span<const double> x) {
  return {std::pow(10.0, x[0]), std::pow(10.0, x[1]), std::pow(10.0, x[2]), std::pow(10.0, x[3])};
}

}  // namespace

std::vector<std::uint64_t> pd_validation_seeds(std::uint64_t stage_seed, int episodes) {
  const std::uint64_t base = derive_seed(stage_seed, "validation");
  std::vector<std::uint64_t> seeds;
  for (int k = 0; k < episodes; ++k) seeds.push_back(gait::episode_seed(base, k));
  return seeds;
}

double pd_validation_cost(const PdTuningInputs& in, const metrics::Reference& reference, const PdTracking& pd,
                          int episodes, int* falls) {
  double sum = 0;
  int fell = 0;
  for (int k = 0; k < episodes; ++k) {
    const Rollout r = run_rollout(*in.patient, in.env, pd.tuning_seeds[static_cast<std::size_t>(k)], Drive(&pd),
                                  "pd_tracking validation rollout " + std::to_string(k));
    fell += r.fell ? 1 : 0;
    const metrics::Comparison c =
        metrics::compare_to_reference(reference, r.trajectory, in.metrics.table_alignment);
    sum += c.valid ? c.dissimilarity : std::numeric_limits<double>::infinity();
  }
  if (falls) *falls = fell;
  return sum / episodes;
}

PdTuningResult tune_pd_tracking(const PdTuningInputs& in, const PdTuningOptions& o,
                                const std::function<bool()>& stop) {
  PdTuningResult out;
  metrics::GaitOptions gait;
  gait.body_mass = model::total_mass(in.healthy->spec);
  gait.skip_initial = in.metrics.skip_initial;
  out.pd.reference = healthy_reference_cycle(in.expert, gait);
  out.pd.tuning_seeds = pd_validation_seeds(in.seed, o.episodes);

  /* the cost's reference: the healthy rollouts on the validation seeds that walked the whole window */
  std::vector<Trajectory> healthy;
  for (int k = 0; k < o.episodes; ++k) {
    Rollout r = run_rollout(*in.healthy, in.env, out.pd.tuning_seeds[static_cast<std::size_t>(k)], Drive(),
                            "healthy validation rollout " + std::to_string(k));
    if (!r.fell) healthy.push_back(std::move(r.trajectory));
  }
  if (healthy.empty()) throw std::runtime_error("tune_pd: every healthy validation rollout fell: no reference");
  const metrics::Reference reference = metrics::make_reference(
      healthy, comparison_options(in.healthy->spec, in.metrics, in.env.episode_duration));

  auto cost_at = [&](const control::PdGains& g, int* falls) {
    PdTracking pd = out.pd;
    pd.gains = g;
    return pd_validation_cost(in, reference, pd, o.episodes, falls);
  };
  out.zero_cost = cost_at({}, nullptr);
  const double lp = std::log10(o.kp_start), ld = std::log10(o.kd_start);
  const double up = std::log10(o.kp_max), ud = std::log10(o.kd_max);
  const std::vector<double> x0 = {lp, ld, lp, ld};
  out.start_cost = cost_at(gains_of(x0), nullptr);

  Progress progress("exo-tune pd_tracking", o.max_evaluations, "candidates");
  std::mutex progress_mutex;
  int done = 0;
  double best = std::numeric_limits<double>::infinity();
  std::atomic<bool> stopped{false};
  auto objective = [&](std::span<const double> x) {
    if (stopped.load() || (stop && stop())) {
      stopped = true;
      return std::numeric_limits<double>::infinity();
    }
    const double f = cost_at(gains_of(x), nullptr);
    const std::lock_guard<std::mutex> lock(progress_mutex);
    if (f < best) best = f;
    char extra[64];
    std::snprintf(extra, sizeof extra, "best dissimilarity %.4g", best);
    progress.update(++done, extra);
    return f;
  };
  sim::CmaesOptions co;
  co.sigma = {0.5, 0.5, 0.5, 0.5};  // decades
  co.seed = derive_seed(in.seed, "cmaes");
  co.max_evaluations = o.max_evaluations;
  co.population = o.population;
  co.threads = o.threads;
  co.working_dir = in.work_dir;
  const sim::CmaesResult r = sim::minimize_cmaes(objective, x0, {up - 3, ud - 3, up - 3, ud - 3}, {up, ud, up, ud}, co);
  if (stopped) throw StopRequested();
  progress.finish();
  out.evaluations = r.evaluations;
  /* the best of CMA-ES, the start and zero gains: the baseline is never worse on validation than no torque */
  out.pd.gains = gains_of(r.x);
  out.cost = r.f;
  if (out.start_cost < out.cost) {
    out.pd.gains = gains_of(x0);
    out.cost = out.start_cost;
  }
  if (out.zero_cost <= out.cost) {
    out.pd.gains = {};
    out.cost = out.zero_cost;
  }
  (void)cost_at(out.pd.gains, &out.falls);
  return out;
}

}  // namespace exo::study
