#include "tune/tune.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>

#include "core/eigen_blocking.h"
#include "core/error.h"
#include "gait/walker.h"
#include "sim/cmaes.h"

namespace exo::tune {
namespace {

bool finite_terms(const Evaluation& e) {
  for (double r : e.terms.residuals())
    if (!std::isfinite(r)) return false;
  return std::isfinite(e.terms.total);
}

}  // namespace

std::optional<FreeProblem> check_free(const control::ParamLayout& layout, const std::vector<std::string>& names) {
  std::vector<std::size_t> seen;
  for (std::size_t k = 0; k < names.size(); ++k) {
    const auto i = layout.find(names[k]);
    if (!i) return FreeProblem{k, "unknown controller parameter \"" + names[k] + "\""};
    if (std::find(seen.begin(), seen.end(), *i) != seen.end())
      return FreeProblem{k, "parameter \"" + names[k] + "\" listed twice"};
    seen.push_back(*i);
  }
  return std::nullopt;
}

namespace {

/* the free parameters of a tuning run and their place in the full vector */
struct FreeSet {
  std::vector<std::size_t> index;
  std::vector<double> lower, upper, std;

  control::ReflexGains expand(const control::ReflexGains& base, const double* x) const {
    control::ReflexGains g = base;
    for (std::size_t i = 0; i < index.size(); ++i)
      g.values[index[i]] = std::clamp(x[i], lower[i], upper[i]);
    return g;
  }
};

FreeSet make_free_set(const control::ParamLayout& layout, const std::vector<std::string>& names) {
  FreeSet f;
  auto add = [&](std::size_t i) {
    f.index.push_back(i);
    f.lower.push_back(layout.params[i].lower);
    f.upper.push_back(layout.params[i].upper);
    f.std.push_back(layout.params[i].init_std);
  };
  if (auto bad = check_free(layout, names)) throw InputError("free[" + std::to_string(bad->index) + "]", bad->what);
  if (names.empty()) {
    for (std::size_t i = 0; i < layout.size(); ++i) add(i);
  } else {
    for (const std::string& n : names) add(*layout.find(n));
  }
  return f;
}

/* the best point seen so far (for progress and for the result) */
struct Best {
  std::mutex mutex;
  double cost = std::numeric_limits<double>::infinity();
  double speed = 0;
  void offer(const Evaluation& e) {
    std::lock_guard<std::mutex> lock(mutex);
    if (finite_terms(e) && e.terms.total < cost) {
      cost = e.terms.total;
      speed = e.average_speed;
    }
  }
};

/* Ceres cost: residuals of one rollout; the Jacobian by central differences, all 2n + 1 rollouts in
 * parallel */
class RolloutCost final : public ceres::CostFunction {
 public:
  RolloutCost(const sim::Model& model, const control::ControllerSpec& controller,
              const control::ReflexGains& base, const model::InitialState& init,
              const TuneOptions& options, const FreeSet& free, std::atomic<int>& evaluations,
              Best& best)
      : model_(model),
        controller_(controller),
        base_(base),
        init_(init),
        options_(options),
        free_(free),
        evaluations_(evaluations),
        best_(best) {
    set_num_residuals(static_cast<int>(gait::objective_term_names().size()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(free.index.size()));
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double* x = parameters[0];
    const std::size_t n = free_.index.size();
    const bool jac = jacobians != nullptr && jacobians[0] != nullptr;
    std::vector<control::ReflexGains> points{free_.expand(base_, x)};
    std::vector<double> xp(n), xm(n);
    if (jac) {
      std::vector<double> y(x, x + n);
      for (std::size_t i = 0; i < n; ++i) {
        const double h = options_.relative_step * std::max(std::abs(x[i]), options_.min_scale);
        xp[i] = std::min(x[i] + h, free_.upper[i]);
        xm[i] = std::max(x[i] - h, free_.lower[i]);
        y[i] = xp[i];
        points.push_back(free_.expand(base_, y.data()));
        y[i] = xm[i];
        points.push_back(free_.expand(base_, y.data()));
        y[i] = x[i];
      }
    }
    const std::vector<Evaluation> ev = evaluate_many(model_, controller_, points, init_, options_);
    evaluations_ += static_cast<int>(ev.size());
    best_.offer(ev[0]);
    if (!finite_terms(ev[0])) return false;
    const std::vector<double> r0 = ev[0].terms.residuals();
    const std::size_t m = r0.size();
    std::copy(r0.begin(), r0.end(), residuals);
    if (jac) {
      for (std::size_t i = 0; i < n; ++i) {
        const std::vector<double> rp = ev[1 + 2 * i].terms.residuals(),
                                  rm = ev[2 + 2 * i].terms.residuals();
        const double dx = xp[i] - xm[i];
        for (std::size_t r = 0; r < m; ++r) {
          const double d = dx > 0 ? (rp[r] - rm[r]) / dx : 0.0;
          jacobians[0][r * n + i] = std::isfinite(d) ? d : 0.0;
        }
      }
    }
    return true;
  }

 private:
  const sim::Model& model_;
  const control::ControllerSpec& controller_;
  const control::ReflexGains& base_;
  const model::InitialState& init_;
  const TuneOptions& options_;
  const FreeSet& free_;
  std::atomic<int>& evaluations_;
  Best& best_;
};

class ProgressCallback final : public ceres::IterationCallback {
 public:
  ProgressCallback(const TuneOptions& o, std::atomic<int>& evaluations, Best& best, int planned)
      : o_(o), evaluations_(evaluations), best_(best), planned_(planned) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (o_.progress) {
      TuneProgress p;
      p.phase = "ceres";
      p.evaluations = evaluations_.load();
      p.max_evaluations = planned_;
      p.iteration = s.iteration;
      std::lock_guard<std::mutex> lock(best_.mutex);
      p.best_cost = best_.cost;
      p.best_speed = best_.speed;
      o_.progress(p);
    }
    if (o_.stop && o_.stop()) {
      stopped = true;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    return ceres::SOLVER_CONTINUE;
  }
  bool stopped = false;

 private:
  const TuneOptions& o_;
  std::atomic<int>& evaluations_;
  Best& best_;
  int planned_;
};

TuneOptions with_duration(const TuneOptions& o) {
  TuneOptions c = o;
  c.objective.max_duration = o.rollout.duration;
  c.rollout.record_every = 1;  // measures read every control step
  return c;
}

}  // namespace

std::optional<std::string> TuneOptions::validate() const {
  if (!(rollout.duration > 0)) return "rollout duration must be > 0";
  if (threads < 1) return "threads must be ≥ 1";
  if (cmaes_evaluations < 0 || ceres_iterations < 0 || cmaes_population < 0)
    return "budgets must be ≥ 0";
  if (!(cmaes_sigma_factor > 0)) return "cmaes_sigma_factor must be > 0";
  if (!(relative_step > 0 && relative_step < 1)) return "relative_step must be in (0, 1)";
  if (!(min_scale > 0)) return "min_scale must be > 0";
  if (episodes < 1) return "episodes must be ≥ 1";
  if (!(offset_std >= 0)) return "offset_std must be ≥ 0";
  return std::nullopt;
}

namespace {

/* The fields of ObjectiveTerms that add up over episodes (all but the signed speed residual). */
std::array<double*, 10> additive_terms(gait::ObjectiveTerms& t) {
  return {&t.gait,         &t.effort,   &t.ankle,
          &t.knee,         &t.grf,      &t.speed,
          &t.total,        &t.raw_gait, &t.cost_of_transport,
          &t.average_speed};
}

/* One rollout from the start + extra offsets, scored. */
Evaluation evaluate_episode(const sim::Model& model, const control::ControllerSpec& controller,
                            const control::ReflexGains& gains, const model::InitialState& init,
                            const TuneOptions& o,
                            const std::array<double, sim::kNumCoords>& extra) {
  gait::RolloutOptions ro = o.rollout;
  ro.stop = {};
  for (int i = 0; i < sim::kNumCoords; ++i) ro.start.extra_offsets[i] += extra[i];
  /* a candidate that makes the integrator crawl is scored as a failure at that time, not waited for
   */
  if (ro.max_integrator_steps_per_control_step <= 0) ro.max_integrator_steps_per_control_step = 50;
  const gait::RolloutResult r = gait::rollout(model, controller, gains, init, ro);
  Evaluation e;
  e.status = r.status;
  e.end_time = r.end_time;
  e.average_speed = r.average_speed();
  e.terms =
      gait::compute_objective(r.trajectory, model.total_mass(), model.body_weight(), o.objective);
  if (r.status == sim::SimStatus::kNumericalFailure ||
      r.status == sim::SimStatus::kIntegratorFailure) {
    /* a blow-up is scored like a fall at its time (the trajectory up to there is valid) */
    e.terms.total = std::isfinite(e.terms.total) ? e.terms.total : 1e6;
  }
  return e;
}

}  // namespace

Evaluation evaluate_gains(const sim::Model& model, const control::ControllerSpec& controller,
                          const control::ReflexGains& gains, const model::InitialState& init,
                          const TuneOptions& options) {
  const TuneOptions o = with_duration(options);
  Evaluation e = evaluate_episode(model, controller, gains, init, o, {});
  if (o.episodes <= 1) return e;
  /* Mean over episodes of every additive term; the signed speed residual keeps the squares summing
     to the total (√ of the mean speed term, with the mean residual's sign). */
  gait::ObjectiveTerms sum = e.terms;
  const auto sum_terms = additive_terms(sum);
  double speed_sum = e.average_speed, residual_sum = e.terms.speed_residual;
  for (int k = 1; k < o.episodes; ++k) {
    Evaluation ek = evaluate_episode(model, controller, gains, init, o, episode_start_offsets(o, k));
    const auto terms = additive_terms(ek.terms);
    for (std::size_t i = 0; i < terms.size(); ++i) *sum_terms[i] += *terms[i];
    speed_sum += ek.average_speed;
    residual_sum += ek.terms.speed_residual;
    if (ek.end_time < e.end_time) e.status = ek.status, e.end_time = ek.end_time;
  }
  const double n = o.episodes;
  for (double* a : sum_terms) *a /= n;
  sum.speed_residual = std::copysign(std::sqrt(sum.speed), residual_sum);
  e.terms = sum;
  e.average_speed = speed_sum / n;
  return e;
}

std::vector<Evaluation> evaluate_many(const sim::Model& model,
                                      const control::ControllerSpec& controller,
                                      const std::vector<control::ReflexGains>& points,
                                      const model::InitialState& init, const TuneOptions& options) {
  std::vector<Evaluation> out(points.size());
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i = next++; i < points.size(); i = next++)
      out[i] = evaluate_gains(model, controller, points[i], init, options);
  };
  const int n = std::min<int>(options.threads, static_cast<int>(points.size()));
  std::vector<std::thread> pool;
  for (int t = 1; t < n; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  return out;
}

TuneResult tune_gains(const sim::Model& model, const control::ControllerSpec& controller,
                      const control::ReflexGains& initial, const model::InitialState& init,
                      const TuneOptions& options) {
  if (auto err = options.validate()) throw InputError("tuning", *err);
  pin_eigen_cache_sizes();  // Ceres's dense solvers are Eigen's (libceres.a shares Eigen's cache-size static)
  const TuneOptions o = with_duration(options);
  if (!control::gains_within_bounds(controller.layout, initial))
    throw InputError("tuning", "the initial gains are outside their bounds");
  const FreeSet free = make_free_set(controller.layout, o.free);
  const std::size_t n = free.index.size();

  TuneResult res;
  std::atomic<int> evaluations{0};
  Best best;
  res.initial = evaluate_gains(model, controller, initial, init, o);
  ++evaluations;
  best.offer(res.initial);
  res.gains = initial;
  res.after_cmaes = res.initial;

  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = initial.values[free.index[i]];

  /* CMA-ES seed: minimise the total objective */
  if (o.cmaes_evaluations > 0) {
    sim::CmaesOptions co;
    co.seed = o.seed;
    co.max_evaluations = o.cmaes_evaluations;
    co.population = o.cmaes_population;
    co.threads = o.threads;
    co.working_dir = o.work_dir;
    for (std::size_t i = 0; i < n; ++i) co.sigma.push_back(o.cmaes_sigma_factor * free.std[i]);
    const int lambda = o.cmaes_population > 0
                           ? o.cmaes_population
                           : 4 + static_cast<int>(std::floor(3 * std::log(static_cast<double>(n))));
    std::atomic<int> cma_count{0};
    std::atomic<bool> stopped{false};
    std::mutex progress_mutex;
    auto objective = [&](std::span<const double> y) -> double {
      if (stopped.load() || (o.stop && o.stop())) {
        stopped = true;
        return 1e30;  // finish the remaining generation cheaply; the best point is kept below
      }
      const Evaluation e =
          evaluate_gains(model, controller, free.expand(initial, y.data()), init, o);
      best.offer(e);
      const int k = ++cma_count;
      ++evaluations;
      if (o.progress && k % lambda == 0) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        TuneProgress p;
        p.phase = "cmaes";
        p.evaluations = evaluations.load();
        p.max_evaluations = o.cmaes_evaluations;
        p.iteration = k / lambda;
        {
          std::lock_guard<std::mutex> lb(best.mutex);
          p.best_cost = best.cost;
          p.best_speed = best.speed;
        }
        o.progress(p);
      }
      return finite_terms(e) ? e.terms.total : 1e30;
    };
    const sim::CmaesResult cr = sim::minimize_cmaes(objective, x, free.lower, free.upper, co);
    res.cmaes_evaluations = cma_count.load();
    res.stopped = stopped.load();
    const control::ReflexGains g = free.expand(initial, cr.x.data());
    const Evaluation e = evaluate_gains(model, controller, g, init, o);
    ++evaluations;
    if (finite_terms(e) && e.terms.total < res.initial.terms.total) {
      x = cr.x;
      res.gains = g;
      res.after_cmaes = e;
    }
  }
  res.final = res.after_cmaes;

  /* Ceres: bounded trust region on the residuals */
  if (o.ceres_iterations > 0 && !res.stopped) {
    const control::ReflexGains base = res.gains;
    ceres::Problem::Options po;
    po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
    ceres::Problem problem(po);
    problem.AddResidualBlock(
        new RolloutCost(model, controller, base, init, o, free, evaluations, best), nullptr,
        x.data());
    for (std::size_t i = 0; i < n; ++i) {
      problem.SetParameterLowerBound(x.data(), static_cast<int>(i), free.lower[i]);
      problem.SetParameterUpperBound(x.data(), static_cast<int>(i), free.upper[i]);
    }
    ceres::Solver::Options so;
    so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = o.ceres_iterations;
    so.num_threads = 1;  // parallelism is inside the cost (the 2n + 1 rollouts)
    so.logging_type = ceres::SILENT;
    so.minimizer_progress_to_stdout = false;
    so.function_tolerance = 1e-6;
    so.gradient_tolerance = 1e-10;
    so.parameter_tolerance = 1e-8;
    ProgressCallback cb(o, evaluations, best,
                        evaluations.load() + o.ceres_iterations * static_cast<int>(2 * n + 2));
    so.callbacks.push_back(&cb);
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    res.ceres_ran = true;
    res.ceres_usable = summary.IsSolutionUsable();
    res.ceres_iterations = static_cast<int>(summary.iterations.size());
    res.ceres_report = summary.FullReport();
    res.ceres_brief = summary.BriefReport();
    res.stopped = res.stopped || cb.stopped;
    if (res.ceres_usable) {
      const control::ReflexGains g = free.expand(base, x.data());
      const Evaluation e = evaluate_gains(model, controller, g, init, o);
      ++evaluations;
      if (finite_terms(e) && e.terms.total <= res.final.terms.total) {
        res.gains = g;
        res.final = e;
      }
    }
  } else {
    res.ceres_usable = true;
  }
  res.evaluations = evaluations.load();
  return res;
}

std::array<double, sim::kNumCoords> episode_start_offsets(const TuneOptions& options, int k) {
  if (k <= 0) return {};
  return gait::draw_offsets(options.offset_seed + static_cast<std::uint64_t>(k), options.offset_std);
}

Verification verify_gains(const sim::Model& model, const control::ControllerSpec& controller,
                          const control::ReflexGains& gains, const model::InitialState& init,
                          const TuneOptions& options, double duration) {
  gait::RolloutOptions vo;
  vo.duration = duration;
  Verification v;
  v.rollout = gait::rollout(model, controller, gains, init, vo);
  for (int k = 1; k < options.episodes && !v.rollout.failed(); ++k) {
    gait::RolloutOptions vk = vo;
    vk.start.extra_offsets = episode_start_offsets(options, k);
    gait::RolloutResult rk = gait::rollout(model, controller, gains, init, vk);
    if (rk.failed()) v.rollout = std::move(rk), v.episode = k;
  }
  v.speed = gait::compute_average_speed(v.rollout.trajectory, 2.0);
  return v;
}

}  // namespace exo::tune
