#include "study/robustness.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/conditions.h"
#include "core/error.h"
#include "core/progress.h"
#include "core/rng.h"
#include "gait/walker.h"
#include "io/hdf5.h"
#include "metrics/push_recovery.h"

namespace exo::study {

std::optional<std::string> RobustnessOptions::validate(double duration) const {
  auto num = [](double x) { return std::to_string(x); };
  if (push_latest < push_earliest)
    return "push_latest: expected >= push_earliest (" + num(push_earliest) + "), got " + num(push_latest);
  if (block > long_duration) return "block: expected <= long_duration (" + num(long_duration) + "), got " + num(block);
  if (push_earliest < recovery_pre_window)
    return "push_earliest: expected >= recovery_pre_window (" + num(recovery_pre_window) + "), got " +
           num(push_earliest);
  if (push_latest + push_duration + recovery_window > duration)
    return "push_latest: expected the push and its recovery window within the evaluation's duration (" +
           num(duration) + " s), got " + num(push_latest) + " + " + num(push_duration) + " + " + num(recovery_window);
  return std::nullopt;
}

env::Push scheduled_push(const RobustnessOptions& o, std::uint64_t episode_seed, double policy_period,
                         double weight, int direction) {
  Rng rng(derive_seed(episode_seed, "push time"));
  const auto slots = static_cast<std::uint64_t>(std::floor((o.push_latest - o.push_earliest) / policy_period + 1e-9));
  const double start = o.push_earliest + static_cast<double>(rng.below(slots + 1)) * policy_period;
  return env::Push{start, o.push_duration, direction * o.push_fraction * weight};
}

namespace {

using Rows = std::vector<std::vector<metrics::NamedValue>>;

Node number(double x) { return exact_number_node(x); }

/* one test's rollouts of every condition, run through `one` (condition, rollout k) */
struct TestRun {
  std::vector<Condition> conditions;
  std::vector<std::vector<Rollout>> rollouts;  // per condition
  int falls(std::size_t c) const {
    int n = 0;
    for (const Rollout& r : rollouts[c]) n += r.fell ? 1 : 0;
    return n;
  }
  std::vector<Trajectory> walked_healthy() const {
    std::vector<Trajectory> out;
    for (std::size_t c = 0; c < conditions.size(); ++c)
      if (conditions[c].subject == ConditionSubject::kHealthy)
        for (const Rollout& r : rollouts[c])
          if (!r.fell) out.push_back(r.trajectory);
    if (out.empty()) throw std::runtime_error("robustness: every healthy rollout of a test fell: no reference");
    return out;
  }
};

class Runner {
 public:
  Runner(const RobustnessInputs& in, const RobustnessOptions& o, const std::function<bool()>& stop)
      : in_(in), o_(o), stop_(stop), conditions_(conditions_with(in.drives)),
        progress_("exo-robustness", static_cast<double>(conditions_.size()) * o.episodes * 4, "rollouts") {}

  /* every condition's `episodes` rollouts of test `test` under `env`; `push` gives rollout k's push, if any */
  TestRun run(const std::string& test, const env::ExoEnvOptions& env,
              const std::function<std::optional<env::Push>(std::uint64_t seed, const Subject&)>& push) {
    TestRun t;
    t.conditions = conditions_;
    const std::uint64_t base = derive_seed(in_.seed, test);
    for (const Condition& c : conditions_) {
      const Subject& subject = c.subject == ConditionSubject::kHealthy ? *in_.healthy : *in_.patient;
      std::vector<Rollout> rs;
      for (int k = 0; k < o_.episodes; ++k) {
        if (stop_ && stop_()) throw StopRequested();
        const std::uint64_t seed = gait::episode_seed(base, k);
        RolloutPerturbation p;
        if (push) p.push = push(seed, subject);
        rs.push_back(run_rollout(subject, env, seed, drive_of(c, in_.drives),
                                 test + " " + c.name + " rollout " + std::to_string(k), p));
        progress_.update(++done_, test + " " + c.name + (rs.back().fell ? " fell" : " ok"));
      }
      t.rollouts.push_back(std::move(rs));
    }
    return t;
  }
  void finish() { progress_.finish(); }
  const std::vector<Condition>& conditions() const { return conditions_; }

 private:
  const RobustnessInputs& in_;
  const RobustnessOptions& o_;
  const std::function<bool()>& stop_;
  std::vector<Condition> conditions_;
  Progress progress_;
  int done_ = 0;
};

/* Table 1's figures of every rollout of `rollouts` over [from, to] against the walked healthy rollouts */
Rows table1_rows(const RobustnessInputs& in, const std::vector<Trajectory>& healthy,
                 const std::vector<Rollout>& rollouts, double from, double to) {
  metrics::ComparisonOptions copt = comparison_options(in.healthy->spec, in.metrics, to);
  copt.skip_initial = from;
  const metrics::Reference reference = metrics::make_reference(healthy, copt);
  Rows rows;
  for (const Rollout& r : rollouts) {
    const metrics::Comparison t = metrics::compare_to_reference(reference, r.trajectory, in.metrics.table_alignment);
    const metrics::Comparison g =
        metrics::compare_to_reference(reference, r.trajectory, metrics::Alignment::kGaitCycle);
    rows.push_back({{"mse", "rad2", t.mse},
                    {"dissimilarity", "1", t.dissimilarity},
                    {"gait_cycle_mse", "rad2", g.mse},
                    {"phase_mse", "rad2", t.mse - g.mse},
                    {"fell", "1", r.fell ? 1.0 : 0.0}});
  }
  return rows;
}

Node metric_group(io::H5Writer& w, const std::string& group, const Rows& rows) {
  Node entry = Node::make_map({}, "");
  write_named(w, group, rows, metrics::summarise(rows), entry);
  return entry;
}

Node long_walk(io::H5Writer& w, const RobustnessInputs& in, const RobustnessOptions& o, const TestRun& t) {
  const std::vector<Trajectory> healthy = t.walked_healthy();
  Node out = Node::make_map({}, "");
  out.set("duration", number(o.long_duration));
  out.set("block", number(o.block));
  Node by = Node::make_map({}, "");
  for (std::size_t c = 0; c < t.conditions.size(); ++c) {
    const std::string name = t.conditions[c].name, g = "/long_walk/" + name;
    Node e = Node::make_map({}, "");
    e.set("falls", number(t.falls(c)));
    e.set("n", number(static_cast<double>(t.rollouts[c].size())));
    e.set("whole", metric_group(w, g + "/whole", table1_rows(in, healthy, t.rollouts[c], in.metrics.skip_initial,
                                                             o.long_duration)));
    Node blocks = Node::make_sequence({}, "");
    for (double b = 0; b + 1e-9 < o.long_duration; b += o.block) {
      const double from = std::max(b, in.metrics.skip_initial), to = std::min(b + o.block, o.long_duration);
      if (to <= from) continue;
      Node blk = metric_group(w, g + "/block_" + std::to_string(static_cast<int>(std::lround(b))),
                              table1_rows(in, healthy, t.rollouts[c], from, to));
      blk.set("from", number(from));
      blk.set("to", number(to));
      blocks.push_back(blk);
    }
    e.set("blocks", blocks);
    by.set(name, e);
  }
  out.set("conditions", by);
  return out;
}

Node offsets(io::H5Writer& w, const RobustnessInputs& in, double offset_std, const TestRun& t) {
  const std::vector<Trajectory> healthy = t.walked_healthy();
  Node out = Node::make_map({}, "");
  out.set("offset_std", number(offset_std));
  Node by = Node::make_map({}, "");
  for (std::size_t c = 0; c < t.conditions.size(); ++c) {
    Node e = metric_group(w, std::string("/offsets/") + t.conditions[c].name,
                          table1_rows(in, healthy, t.rollouts[c], in.metrics.skip_initial, in.env.episode_duration));
    e.set("falls", number(t.falls(c)));
    by.set(t.conditions[c].name, e);
  }
  out.set("conditions", by);
  return out;
}

Node push_direction(io::H5Writer& w, const std::string& group, const RobustnessOptions& o,
                    const std::vector<Rollout>& rollouts, double policy_period, double weight, int direction) {
  metrics::PushRecoveryOptions ro;
  ro.tolerance = o.recovery_tolerance;
  ro.window = o.recovery_window;
  ro.pre_window = o.recovery_pre_window;
  Rows rows;
  int falls = 0, recovered = 0;
  for (std::size_t k = 0; k < rollouts.size(); ++k) {
    const env::Push p = scheduled_push(o, static_cast<std::uint64_t>(rollouts[k].trajectory.seed), policy_period, weight, direction);
    metrics::PushRecovery r = metrics::push_recovery(rollouts[k].trajectory, p.start, p.start + p.duration, ro);
    /* a walker that falls later has not recovered, whatever its speed did in between */
    if (rollouts[k].fell) r.recovery_time = std::numeric_limits<double>::quiet_NaN();
    falls += rollouts[k].fell ? 1 : 0;
    recovered += r.recovered() ? 1 : 0;
    rows.push_back({{"push_time", "s", p.start},
                    {"impulse", "N.s", rollouts[k].push_impulse},
                    {"pre_push_speed", "m/s", r.pre_push_speed},
                    {"recovery_time", "s", r.recovery_time},
                    {"fell", "1", rollouts[k].fell ? 1.0 : 0.0}});
  }
  Node e = metric_group(w, group, rows);
  e.set("falls", number(falls));
  e.set("recovered", number(recovered));
  return e;
}

}  // namespace

Node run_robustness(const RobustnessInputs& in, const RobustnessOptions& o, const std::string& h5_path,
                    const io::Provenance& provenance, const std::function<bool()>& stop) {
  io::H5Writer w(h5_path);
  w.set_provenance(provenance);
  Node tree = Node::make_map({}, "");
  if (!o.enabled) {
    tree.set("enabled", bool_node(false));  // only when off: the walks' tree is as it was before the switch
    w.set_attribute("/", "enabled", std::int64_t{0});
    w.commit();
    return tree;
  }
  Runner runner(in, o, stop);
  tree.set("episodes", number(o.episodes));

  env::ExoEnvOptions long_env = in.env;
  long_env.episode_duration = o.long_duration;
  tree.set("long_walk", long_walk(w, in, o, runner.run("long_walk", long_env, nullptr)));

  env::ExoEnvOptions offset_env = in.env;
  offset_env.offset_std = in.env.offset_std * o.offset_scale;
  tree.set("offsets", offsets(w, in, offset_env.offset_std, runner.run("offsets", offset_env, nullptr)));

  Node push = Node::make_map({}, "");
  push.set("fraction", number(o.push_fraction));
  push.set("force", number(o.push_fraction * in.healthy->model->body_weight()));
  push.set("duration", number(o.push_duration));
  push.set("tolerance", number(o.recovery_tolerance));
  Node by = Node::make_map({}, "");
  std::vector<Node> per_condition(runner.conditions().size(), Node::make_map({}, ""));
  for (const int direction : {+1, -1}) {
    const std::string label = direction > 0 ? "forward" : "backward";
    const TestRun t = runner.run("push", in.env, [&](std::uint64_t seed, const Subject& s) {
      return std::optional<env::Push>(
          scheduled_push(o, seed, in.env.policy_period, s.model->body_weight(), direction));
    });
    for (std::size_t i = 0; i < t.conditions.size(); ++i) {
      const Subject& s = t.conditions[i].subject == ConditionSubject::kHealthy ? *in.healthy : *in.patient;
      per_condition[i].set(label, push_direction(w, "/push/" + label + "/" + t.conditions[i].name, o, t.rollouts[i],
                                                 in.env.policy_period, s.model->body_weight(), direction));
    }
  }
  for (std::size_t i = 0; i < runner.conditions().size(); ++i) by.set(runner.conditions()[i].name, per_condition[i]);
  push.set("conditions", by);
  tree.set("push", push);
  runner.finish();
  w.commit();
  return tree;
}

}  // namespace exo::study
