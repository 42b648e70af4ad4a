// The sweep's end: every job's results combined in job order into sweep.h5, sweep.json and selected.json, with the
// statistics over seeds and the selection rule.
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

namespace {

/* mean and sample SD over seeds (metrics::compute_stat); the SD of fewer than two seeds is unknown, not 0 */
using Stat = metrics::Stat;
Stat stat_of(const std::vector<double>& v) {
  Stat s = metrics::compute_stat(v);
  if (s.n < 2) s.sd = NAN;
  return s;
}

Node stat_node(const Stat& s) {
  Node n = Node::make_map({}, "");
  n.set("mean", number_node(s.mean));
  n.set("sd", number_node(s.sd));
  n.set("n", number_node(s.n));
  return n;
}

double number_at(const Node& tree, const std::string& path, const std::string& file) {
  const Node* n = tree.find_path(path);
  if (n == nullptr) throw InputError(file, "no " + path);
  if (n->is_null()) return NAN;
  if (!n->is_number()) throw InputError(file, path + ": expected a number, got " + n->describe());
  return n->as_double();
}

std::vector<double> numbers_at(const Node& tree, const std::string& path, const std::string& file) {
  const Node* n = tree.find_path(path);
  if (n == nullptr || !n->is_sequence()) throw InputError(file, "no list " + path);
  std::vector<double> v;
  for (const Node& x : n->items()) v.push_back(x.is_null() ? NAN : x.as_double());
  return v;
}

const char* const kSelectionRule =
    "lowest mean validation dissimilarity (corrected vs healthy, %s alignment) over the training seeds; ties: fewer "
    "falls, then the earlier point";

}  // namespace

Node Sweep::finish(const std::string& h5, const std::string& json, const std::string& selected,
                   const Node& timing) const {
  const std::string a = metrics::to_string(options_.alignment);
  const std::size_t np = options_.points.size(), ns = options_.seeds.size();
  struct PointResult {
    std::vector<double> dis, mse, mae, speed;
    int falls = 0, rollouts = 0;
    Stat d, m, e, v;
  };
  std::vector<PointResult> res(np);
  io::H5Writer w(h5);
  w.set_provenance(in_.provenance);
  Node points = Node::make_sequence({}, "");
  Node reference = Node::make_map({}, "");
  Node job_s = Node::make_map({}, "");
  double job_s_sum = 0;
  std::vector<Node> seed_nodes(np, Node::make_sequence({}, ""));
  for (std::size_t pi = 0; pi < np; ++pi) {
    const SweepPoint& p = options_.points[pi];
    const std::string group = "/points/" + p.label;
    w.create_group(group);
    for (std::size_t si = 0; si < ns; ++si) {
      const int job = static_cast<int>(pi * ns + si);
      const std::string dir = job_dir(job);
      const Node jj = io::load_json_file(dir + "/job.json");
      if (jj.get_string("key", "") != job_key(job))
        throw std::runtime_error(dir + "/job.json: not a finished job of this sweep (its key differs)");
      const std::string mfile = dir + "/metrics.json";
      const Node m = io::load_json_file(mfile);
      const std::string c = "comparison." + a + ".corrected.";
      const double dis = number_at(m, c + "dissimilarity.mean", mfile), mse = number_at(m, c + "mse.mean", mfile),
                   mae = number_at(m, c + "mae.mean", mfile);
      const int falls = static_cast<int>(number_at(m, "falls.corrected.falls", mfile));
      const int rollouts = static_cast<int>(number_at(m, "falls.corrected.rollouts", mfile));
      const double speed = number_at(jj, "conditions.corrected.mean_speed", dir + "/job.json");
      PointResult& r = res[pi];
      r.dis.push_back(dis), r.mse.push_back(mse), r.mae.push_back(mae), r.speed.push_back(speed);
      r.falls += falls, r.rollouts += rollouts;
      if (job == 0) {
        Node pa = Node::make_map({}, "");
        const std::string pc = "comparison." + a + ".pathological.";
        for (const char* k : {"dissimilarity", "mse", "mae"}) {
          Stat s;
          s.mean = number_at(m, pc + k + ".mean", mfile);
          s.sd = number_at(m, pc + k + ".sd", mfile);
          s.n = static_cast<int>(number_at(m, pc + k + ".n", mfile));
          pa.set(k, stat_node(s));
        }
        pa.set("falls", number_node(number_at(m, "falls.pathological.falls", mfile)));
        pa.set("rollouts", number_node(number_at(m, "falls.pathological.rollouts", mfile)));
        pa.set("speed", number_node(number_at(jj, "conditions.pathological.mean_speed", dir + "/job.json")));
        reference.set("pathological", pa);
        w.create_group("/reference/pathological");
        for (const char* k : {"dissimilarity", "mse", "mae"})
          w.set_attribute("/reference/pathological", std::string(k) + "_mean", number_at(m, pc + k + ".mean", mfile));
      }
      /* per seed: the validation rollouts' values and the training curve */
      const int seed = options_.seeds[si];
      const std::string sg = group + "/seed_" + std::to_string(seed);
      w.create_group(sg);
      w.write_vector(sg + "/dissimilarity", numbers_at(m, c + "dissimilarity.rollouts", mfile), "");
      w.write_vector(sg + "/mse", numbers_at(m, c + "mse.rollouts", mfile), "rad^2");
      w.write_vector(sg + "/mae", numbers_at(m, c + "mae.rollouts", mfile), "rad");
      w.set_attribute(sg, "falls", static_cast<std::int64_t>(falls));
      w.set_attribute(sg, "rollouts", static_cast<std::int64_t>(rollouts));
      w.set_attribute(sg, "speed", speed);
      w.set_attribute(sg, "steps", static_cast<std::int64_t>(jj.get_int("steps", 0)));
      const Table log = io::read_csv_log(dir + "/log.csv");
      const auto column = [&](const std::string& name) {
        std::vector<double> v;
        const auto it = std::find(log.columns.begin(), log.columns.end(), name);
        if (it == log.columns.end()) return v;
        const std::size_t k = static_cast<std::size_t>(it - log.columns.begin());
        for (const auto& row : log.rows) v.push_back(row[k]);
        return v;
      };
      w.write_vector(sg + "/training/steps", column("time/total_timesteps"), "steps");
      w.write_vector(sg + "/training/ep_rew_mean", column("rollout/ep_rew_mean"), "");
      w.write_vector(sg + "/training/ep_len_mean", column("rollout/ep_len_mean"), "steps");
      if (const Node* ws = jj.find("wall_s"); ws && ws->is_number()) {
        job_s.set(job_label(job), *ws);
        job_s_sum += ws->as_double();
      }
      Node sn = Node::make_map({}, "");
      sn.set("seed", number_node(seed));
      sn.set("dissimilarity", number_node(dis));
      sn.set("mse", number_node(mse));
      sn.set("mae", number_node(mae));
      sn.set("falls", number_node(falls));
      sn.set("rollouts", number_node(rollouts));
      sn.set("speed", number_node(speed));
      sn.set("steps", integer_node(static_cast<std::int64_t>(jj.get_int("steps", 0))));
      seed_nodes[pi].push_back(sn);
    }
    PointResult& r = res[pi];
    r.d = stat_of(r.dis), r.m = stat_of(r.mse), r.e = stat_of(r.mae), r.v = stat_of(r.speed);
  }
  /* rank: mean dissimilarity (non-finite last), then falls, then point order */
  std::vector<std::size_t> order(np);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    const bool fx = std::isfinite(res[x].d.mean), fy = std::isfinite(res[y].d.mean);
    if (fx != fy) return fx;
    if (fx && res[x].d.mean != res[y].d.mean) return res[x].d.mean < res[y].d.mean;
    return res[x].falls < res[y].falls;
  });
  std::vector<int> rank(np);
  for (std::size_t k = 0; k < np; ++k) rank[order[k]] = static_cast<int>(k) + 1;
  const SweepPoint& best = options_.points[order.front()];

  std::string paper_label;
  for (const SweepPoint& p : options_.points)
    if (p.weights == paper_best_weights()) paper_label = p.label;
  for (std::size_t pi = 0; pi < np; ++pi) {
    const SweepPoint& p = options_.points[pi];
    const PointResult& r = res[pi];
    const std::string group = "/points/" + p.label;
    for (const auto& [t, wt] : p.weights) w.set_attribute(group, "w_" + t, wt);
    w.set_attribute(group, "rank", static_cast<std::int64_t>(rank[pi]));
    const std::pair<const char*, const Stat*> stats[] = {
        {"dissimilarity", &r.d}, {"mse", &r.m}, {"mae", &r.e}, {"speed", &r.v}};
    for (const auto& [name, s] : stats) {
      w.set_attribute(group, std::string(name) + "_mean", s->mean);
      w.set_attribute(group, std::string(name) + "_sd", s->sd);
    }
    w.set_attribute(group, "falls", static_cast<std::int64_t>(r.falls));
    w.set_attribute(group, "rollouts", static_cast<std::int64_t>(r.rollouts));
    Node pn = Node::make_map({}, "");
    pn.set("label", string_node(p.label));
    pn.set("weights", weights_node(p.weights));
    pn.set("rank", number_node(rank[pi]));
    pn.set("dissimilarity", stat_node(r.d));
    pn.set("mse", stat_node(r.m));
    pn.set("mae", stat_node(r.e));
    Node f = Node::make_map({}, "");
    f.set("total", number_node(r.falls));
    f.set("rollouts", number_node(r.rollouts));
    pn.set("falls", f);
    pn.set("speed", stat_node(r.v));
    pn.set("seeds", seed_nodes[pi]);
    points.push_back(pn);
  }
  char rule[240];
  std::snprintf(rule, sizeof rule, kSelectionRule, a.c_str());
  w.set_attribute("/", "enabled", std::int64_t{1});
  w.set_attribute("/", "alignment", a);
  w.set_attribute("/", "selection", std::string_view(rule));
  w.set_attribute("/", "selected", best.label);
  w.set_attribute("/", "total_steps", static_cast<std::int64_t>(options_.total_steps));
  w.set_attribute("/", "validation_episodes", static_cast<std::int64_t>(options_.validation_episodes));
  w.set_attribute("/", "validation_seed", std::to_string(validation_seed()));
  w.commit();

  Node out = Node::make_map({}, "");
  out.set("enabled", bool_node(true));
  out.set("alignment", string_node(a));
  out.set("selection", string_node(rule));
  out.set("total_steps", integer_node(static_cast<std::int64_t>(options_.total_steps)));
  Node seeds = Node::make_sequence({}, "");
  for (int s : options_.seeds) seeds.push_back(number_node(s));
  out.set("seeds", seeds);
  Node val = Node::make_map({}, "");
  val.set("episodes", number_node(options_.validation_episodes));
  val.set("duration", number_node(validation_duration()));
  val.set("seed", string_node(std::to_string(validation_seed())));
  out.set("validation", val);
  out.set("reference", reference);
  out.set("points", points);
  Node sel = Node::make_map({}, "");
  sel.set("label", string_node(best.label));
  sel.set("weights", weights_node(best.weights));
  out.set("selected", sel);
  Node paper = Node::make_map({}, "");
  paper.set("weights", weights_node(paper_best_weights()));
  paper.set("label", paper_label.empty() ? Node::make_null({}, "") : string_node(paper_label));
  out.set("paper", paper);
  Node t = timing;
  t.set("job_s", job_s);
  t.set("job_s_total", number_node(job_s_sum));
  out.set("timing", t);
  io::write_file_atomic(json, io::to_json(out, 2) + "\n");

  Node s = Node::make_map({}, "");
  s.set("enabled", bool_node(true));
  s.set("label", string_node(best.label));
  s.set("weights", weights_node(best.weights));
  s.set("alignment", string_node(a));
  io::write_file_atomic(selected, io::to_json(s, 2) + "\n");
  return out;
}

}  // namespace exo::study
