#include "study/sweep.h"

#include <algorithm>
#include <chrono>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>

#include "core/error.h"
#include "core/rng.h"
#include "env/exo_env.h"
#include "gait/closed_loop.h"
#include "io/atomic_file.h"
#include "io/checkpoint.h"
#include "io/csv_log.h"
#include "io/hash.h"
#include "io/hdf5.h"
#include "io/json.h"
#include "io/trajectory.h"
#include "metrics/features.h"
#include "rl/trainer.h"
#include "study/comparison.h"
#include "study/episodes.h"
#include "study/evaluation.h"
#include "study/training.h"

namespace exo::study {

namespace fs = std::filesystem;

/* ---------------------------------------------------------------------------------------------------------------- */

struct Sweep::Loaded {
  model::ModelSpec spec;
  std::unique_ptr<Subject> healthy, patient, trained;
  rl::ExpertData expert;
  EvaluationOptions evaluation;
  env::ExoEnvOptions eval_env;
  MetricsOptions metrics;
};

namespace {

/* erases from `section` the keys of `members`, fields of `s` */
template <class S>
void erase_fields(Node& section, const S& s, std::initializer_list<const void*> members) {
  for (const void* m : members) section.erase(key_of(s, m));
}

}  // namespace

Sweep::Sweep(SweepInputs in) : in_(std::move(in)) {
  options_ = make_sweep_options(in_.root.at("sweep"));
  /* the job key: every config a job's result depends on, as written in the config, not the speed-only keys
     (threads, the launcher). It hashes the config text, not write_fields of the read structs, so that a finished
     job's key stays what it was */
  const SweepOptions& so = options_;
  Node relevant = Node::make_map({}, "");
  Node sweep = in_.root.at("sweep");
  erase_fields(sweep, so, {&so.launcher, &so.threads});
  relevant.set("sweep", sweep);
  /* the keys a job overrides (seed, budget, weights) or never reads (the final run's reward, the reported
     evaluation's rollout count and policy) stay out, so the final run's settings do not invalidate the sweep */
  const TrainingConfig tc{};
  Node training = in_.root.at("training");
  erase_fields(training, tc, {&tc.env_threads, &tc.training_seed, &tc.reward, &tc.selection});
  if (Node* t = training.find(key_of(tc, &tc.trainer)))
    erase_fields(*t, tc.trainer, {&tc.trainer.threads, &tc.trainer.total_steps});
  relevant.set("training", training);
  const EvaluationOptions eo{};
  Node evaluation = in_.root.at("evaluation");
  erase_fields(evaluation, eo, {&eo.episodes, &eo.policy});
  relevant.set("evaluation", evaluation);
  for (const char* k : {"model", "subjects", "controller", "metrics"})
    if (const Node* n = in_.root.find(k)) relevant.set(k, *n);
  key_base_ = io::to_json(relevant, -1) + "\nseed " + std::to_string(in_.seed) + "\n" + in_.key_inputs;
}

Sweep::~Sweep() = default;

double Sweep::validation_duration() const { return loaded().evaluation.duration; }

std::uint64_t Sweep::validation_seed() const { return derive_seed(in_.seed, "validation"); }

const SweepPoint& Sweep::point_of(int job) const {
  return options_.points[static_cast<std::size_t>(job) / options_.seeds.size()];
}

int Sweep::seed_of(int job) const { return options_.seeds[static_cast<std::size_t>(job) % options_.seeds.size()]; }

std::string Sweep::job_label(int job) const { return point_of(job).label + "_s" + std::to_string(seed_of(job)); }

std::string Sweep::job_dir(int job) const { return in_.dir + "/jobs/" + job_label(job); }

std::string Sweep::job_key(int job) const {
  const SweepPoint& p = point_of(job);
  const int seed = seed_of(job);
  return io::sha256_hex(key_base_ + "\njob " + job_label(job) + " " + io::to_json(weights_node(p.weights), -1) +
                        " seed " + std::to_string(seed));
}

std::vector<int> Sweep::pending() const {
  std::vector<int> out;
  for (int j = 0; j < jobs(); ++j) {
    const std::string done = job_dir(j) + "/job.json";
    bool finished = false;
    if (io::file_exists(done)) {
      try {
        finished = io::load_json_file(done).get_string("key", "") == job_key(j);
      } catch (const InputError&) {
        finished = false;  // unreadable: the job runs again and replaces it
      }
    }
    if (!finished) out.push_back(j);
  }
  return out;
}

const Sweep::Loaded& Sweep::loaded() const {
  if (loaded_) return *loaded_;
  auto l = std::make_unique<Loaded>();
  const Node& root = in_.root;
  l->spec = load_model(root, in_.base_dir);
  const Node& ev = root.at("evaluation");
  l->evaluation = make_evaluation_options(ev);
  l->evaluation.episodes = options_.validation.episodes;
  if (options_.validation.duration > 0) l->evaluation.duration = options_.validation.duration;
  const Node any_weights = reward_config_node(options_.points.front().weights);  // the subject and env only
  const TrainingConfig t = make_training_config(root.at("training"), in_.seed, &any_weights);
  l->eval_env = make_evaluation_env_options(t.env, l->evaluation, ev);
  l->metrics = make_metrics_options(root.at("metrics"));
  l->healthy = load_subject(root, in_.base_dir, l->evaluation.healthy_subject, in_.healthy_gains);
  l->patient = load_subject(root, in_.base_dir, l->evaluation.patient_subject, in_.patient_gains);
  l->trained = load_subject(root, in_.base_dir, t.subject, in_.training_gains);
  l->expert = make_expert_data(io::load_trajectories(in_.expert), t.env.policy_period, in_.expert);
  loaded_ = std::move(l);
  return *loaded_;
}

TrainingConfig Sweep::job_training(int job) const {
  /* the train stage's reader on the training section with this job's weights, then the job's seed, budget and
     threads */
  const Node weights = reward_config_node(point_of(job).weights);
  TrainingConfig cfg = make_training_config(in_.root.at("training"), in_.seed, &weights);
  cfg.training_seed = seed_of(job);
  cfg.seed = cfg.trainer.seed = derive_training_seed(in_.seed, seed_of(job));
  cfg.trainer.total_steps = options_.total_steps;
  const int threads = options_.threads > 0 ? options_.threads : std::max(1, hardware_threads() / in_.local_ranks);
  cfg.trainer.threads = cfg.env_threads = threads;
  if (options_.checkpoint_every > 0) cfg.checkpoint_every = options_.checkpoint_every;
  cfg.snapshot_steps.clear();  // the final stage's budget curve: a sweep job publishes its policy only
  return cfg;
}

namespace {

/* job.json's `conditions`: falls, mean speed and duration per condition */
Node conditions_node(const std::vector<ConditionSummary>& conditions) {
  Node conds = Node::make_map({}, "");
  for (const ConditionSummary& c : conditions) {
    Node cn = Node::make_map({}, "");
    cn.set("falls", number_node(c.falls));
    cn.set("mean_speed", number_node(c.mean_speed));
    cn.set("mean_duration", number_node(c.mean_duration));
    conds.set(c.name, cn);
  }
  return conds;
}

}  // namespace

void Sweep::run_job(int job, const std::function<bool()>& stop) const {
  const auto t0 = std::chrono::steady_clock::now();
  const Loaded& l = loaded();
  const SweepPoint& p = point_of(job);
  const int seed = seed_of(job);
  const std::string dir = job_dir(job), key = job_key(job), label = job_label(job);
  io::make_real_dir(in_.dir + "/jobs");
  io::make_real_dir(dir);
  io::remove_temp_files(dir);

  const std::string trained = dir + "/trained.json";
  TrainingSummary ts;
  bool have_policy = false;
  if (io::file_exists(trained) && io::file_exists(dir + "/policy.ckpt")) {
    try {
      const Node t = io::load_json_file(trained);
      have_policy = t.get_string("key", "") == key;
      ts.steps = t.get_int("steps", 0);
      ts.iterations = t.get_int("iterations", 0);
      ts.sim_failures = static_cast<long>(t.get_int("sim_failures", 0));
    } catch (const InputError&) {
      have_policy = false;
    }
  }
  if (!have_policy) {
    std::fprintf(stderr, "sweep: %s: training %lld steps\n", label.c_str(), options_.total_steps);
    TrainingFiles files;
    files.work_dir = dir + "/work";
    files.policy = dir + "/policy.ckpt";
    files.log = dir + "/log.csv";
    files.resume_key = key;
    ts = train_policy(job_training(job), *l.trained, l.expert, files, stop);
    Node t = Node::make_map({}, "");
    t.set("key", string_node(key));
    t.set("steps", integer_node(static_cast<std::int64_t>(ts.steps)));
    t.set("iterations", integer_node(static_cast<std::int64_t>(ts.iterations)));
    t.set("sim_failures", integer_node(static_cast<std::int64_t>(ts.sim_failures)));
    io::write_file_atomic(trained, io::to_json(t, 2) + "\n");
  }

  /* the evaluate stage's rollouts on the validation seeds, then the metrics stage's comparison */
  const std::string policy_file = dir + "/policy.ckpt";
  const io::CheckpointData ck = io::load_checkpoint(policy_file);
  const rl::SnapshotPolicy policy(rl::Snapshot{ck.arrays, ck.texts}, policy_file);
  const std::string rollouts = dir + "/rollouts.h5";
  const std::vector<ConditionSummary> conditions =
      run_evaluation(*l.healthy, *l.patient, Drives{&policy, nullptr}, l.eval_env, l.evaluation.episodes, validation_seed(), rollouts,
                     in_.provenance, stop);
  const Node metrics = compare_rollouts(l.spec, rollouts, l.metrics, dir + "/metrics.h5", in_.provenance, stop);
  io::write_file_atomic(dir + "/metrics.json", io::to_json(metrics, 2) + "\n");
  fs::remove(rollouts);  // 30 rollouts per job: the metrics keep what the sweep reports

  Node j = Node::make_map({}, "");
  j.set("key", string_node(key));
  j.set("label", string_node(label));
  j.set("point", string_node(p.label));
  j.set("seed", number_node(seed));
  j.set("weights", weights_node(p.weights));
  j.set("steps", integer_node(static_cast<std::int64_t>(ts.steps)));
  j.set("iterations", integer_node(static_cast<std::int64_t>(ts.iterations)));
  j.set("sim_failures", integer_node(static_cast<std::int64_t>(ts.sim_failures)));
  j.set("conditions", conditions_node(conditions));
  j.set("wall_s", number_node(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()));
  io::write_file_atomic(dir + "/job.json", io::to_json(j, 2) + "\n");
  std::fprintf(stderr, "sweep: %s: done\n", label.c_str());
}

void write_disabled_sweep(const std::string& h5, const std::string& json, const std::string& selected,
                          const io::Provenance& provenance) {
  const std::string reason =
      "sweep.enabled is false in this profile; `exo-pipeline run --profile sweep_medium` runs one";
  io::H5Writer w(h5);
  w.set_provenance(provenance);
  w.set_attribute("/", "enabled", std::int64_t{0});
  w.set_attribute("/", "reason", std::string_view(reason));
  w.commit();
  Node out = Node::make_map({}, "");
  out.set("enabled", bool_node(false));
  out.set("reason", string_node(reason));
  io::write_file_atomic(json, io::to_json(out, 2) + "\n");
  io::write_file_atomic(selected, io::to_json(out, 2) + "\n");
}


}  // namespace exo::study
