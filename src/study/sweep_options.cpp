// The sweep's options (the `sweep` section: its grid or points, seeds, budget, validation, alignment), its reward
// weights as a reward configuration, and the selection that the train stage reads back (selected.json).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "study/comparison.h"
#include "study/sweep.h"

namespace exo::study {

const std::vector<std::string>& sweep_terms() {
  /* the paper's four terms (the env also has sim_failure, a penalty the paper does not weigh) */
  static const std::vector<std::string> terms = {"velocity", "grf", "limit", "disc"};
  return terms;
}

double SweepPoint::weight(const std::string& term) const {
  for (const auto& [t, w] : weights)
    if (t == term) return w;
  return 0;
}

namespace {

std::string point_label(std::size_t i) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "p%02zu", i + 1);
  return buf;
}

/* the cartesian product of per-term values (the first term slowest), less the all-zero point */
std::vector<SweepPoint> grid_points(const std::vector<std::vector<double>>& values) {
  const std::vector<std::string>& terms = sweep_terms();
  std::vector<SweepPoint> out;
  std::vector<std::size_t> at(terms.size(), 0);
  for (;;) {
    SweepPoint p;
    bool any = false;
    for (std::size_t t = 0; t < terms.size(); ++t) {
      p.weights.emplace_back(terms[t], values[t][at[t]]);
      any = any || values[t][at[t]] != 0;
    }
    if (any) {
      p.label = point_label(out.size());
      out.push_back(std::move(p));
    }
    std::size_t t = terms.size();
    while (t > 0 && ++at[t - 1] == values[t - 1].size()) at[--t] = 0;
    if (t == 0) break;
  }
  return out;
}

std::string known_terms() {
  std::string s;
  for (const std::string& t : sweep_terms()) s += (s.empty() ? "" : ", ") + t;
  return s;
}

void check_term(const Node::Entry& e) {
  const std::vector<std::string>& terms = sweep_terms();
  if (std::find(terms.begin(), terms.end(), e.key) == terms.end())
    throw InputError(e.key_mark, e.value.path(), "unknown reward term (expected one of: " + known_terms() + ")");
}

bool plain_label(const std::string& s) {
  if (s.empty() || s.size() > 32) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  return true;
}

double finite_weight(const Node& n) {
  const double w = n.as_double();
  if (!std::isfinite(w)) n.fail("expected a finite weight, got " + n.describe());
  return w;
}

}  // namespace

std::vector<SweepPoint> default_sweep_grid() {
  return grid_points({{0, 10}, {0, -3}, {0, -0.1}, {0, 10}});
}

std::vector<std::pair<std::string, double>> paper_best_weights() {
  return {{"velocity", 10}, {"grf", -3}, {"limit", -0.1}, {"disc", 10}};
}

const std::vector<std::string>& sweep_option_keys() {
  static const std::vector<std::string> keys = {"enabled", "grid",    "points",  "seeds",           "total_steps",
                                                "validation", "alignment", "threads", "checkpoint_every",
                                                "launcher"};
  return keys;
}

SweepOptions make_sweep_options(const Node& s) {
  check_keys(s, sweep_option_keys());
  SweepOptions o;
  o.enabled = s.get_bool("enabled", o.enabled);
  if (s.find("grid") && s.find("points"))
    s.at("points").fail("give either sweep.grid (term → values) or sweep.points (a list of weights), not both");
  if (const Node* g = s.find("grid")) {
    if (!g->is_map()) g->fail("expected a map of reward term → list of weights, got " + g->describe());
    std::vector<std::vector<double>> values(sweep_terms().size(), std::vector<double>{0.0});
    for (const Node::Entry& e : g->entries()) {
      check_term(e);
      const std::size_t t = static_cast<std::size_t>(
          std::find(sweep_terms().begin(), sweep_terms().end(), e.key) - sweep_terms().begin());
      if (!e.value.is_sequence() || e.value.items().empty())
        e.value.fail("expected a non-empty list of weights, got " + e.value.describe());
      values[t].clear();
      for (const Node& v : e.value.items()) {
        const double w = finite_weight(v);
        if (std::find(values[t].begin(), values[t].end(), w) != values[t].end()) v.fail("duplicate weight");
        values[t].push_back(w);
      }
    }
    o.points = grid_points(values);
    if (o.points.empty()) g->fail("the grid has no point with a non-zero weight");
  }
  if (const Node* p = s.find("points")) {
    if (!p->is_map() || p->size() == 0) p->fail("expected a map of label → weights by reward term");
    o.points.clear();
    for (const Node::Entry& item : p->entries()) {
      if (!item.value.is_map()) item.value.fail("expected a map of reward term → weight, got " + item.value.describe());
      if (!plain_label(item.key))
        throw InputError(item.key_mark, item.value.path(), "a point's label is 1 to 32 of [A-Za-z0-9_-]");
      for (const Node::Entry& e : item.value.entries()) check_term(e);
      SweepPoint pt;
      bool any = false;
      for (const std::string& t : sweep_terms()) {
        const Node* w = item.value.find(t);
        pt.weights.emplace_back(t, w ? finite_weight(*w) : 0.0);
        any = any || pt.weights.back().second != 0;
      }
      if (!any) item.value.fail("a point needs at least one non-zero weight");
      for (const SweepPoint& q : o.points)
        if (q.weights == pt.weights) item.value.fail("the same weights as point " + q.label);
      pt.label = item.key;
      o.points.push_back(std::move(pt));
    }
  }
  if (const Node* n = s.find("seeds")) {
    if (!n->is_sequence() || n->items().empty()) n->fail("expected a non-empty list of training seeds");
    o.seeds.clear();
    for (const Node& x : n->items()) {
      const std::int64_t k = x.as_int();
      if (k < 0) x.fail("expected a training seed >= 0, got " + x.describe());
      if (std::find(o.seeds.begin(), o.seeds.end(), k) != o.seeds.end()) x.fail("duplicate training seed");
      o.seeds.push_back(static_cast<int>(k));
    }
  }
  o.total_steps = s.get_int("total_steps", o.total_steps);
  if (o.total_steps < 1) s.at("total_steps").fail("expected at least 1 step per job");
  if (const Node* v = s.find("validation")) {
    check_keys(*v, {"episodes", "duration"});
    o.validation_episodes = static_cast<int>(v->get_int("episodes", o.validation_episodes));
    if (o.validation_episodes < 1) v->at("episodes").fail("expected at least one validation rollout");
    o.validation_duration = v->get_double("duration", o.validation_duration);
    if (!(o.validation_duration >= 0)) v->at("duration").fail("expected a duration >= 0 (0: evaluation.duration)");
  }
  if (const Node* a = s.find("alignment")) o.alignment = parse_alignment(*a);
  o.threads = static_cast<int>(s.get_int("threads", o.threads));
  if (o.threads < 0) s.at("threads").fail("expected threads >= 0 (0: this machine's threads / its ranks)");
  o.checkpoint_every = static_cast<int>(s.get_int("checkpoint_every", o.checkpoint_every));
  if (o.checkpoint_every < 0) s.at("checkpoint_every").fail("expected >= 0 (0: training.checkpoint_every)");
  return o;
}

Node weights_node(const std::vector<std::pair<std::string, double>>& weights) {
  Node n = Node::make_map({}, "");
  for (const auto& [t, w] : weights) n.set(t, number_node(w));
  return n;
}

Node reward_config_node(const std::vector<std::pair<std::string, double>>& weights) {
  Node n = Node::make_map({}, "");
  for (const auto& [t, w] : weights)
    if (w != 0) n.set(t, number_node(w));
  return n;
}

Node selected_weights(const Node& selected, const std::string& file) {
  if (!selected.is_map()) throw InputError(file, "expected a map (the sweep's selected.json)");
  if (!selected.get_bool("enabled", false))
    throw InputError(file, "training.reward: sweep_best needs a sweep, but " +
                               selected.get_string("reason", "the sweep that wrote this file was disabled"));
  const Node* w = selected.find("weights");
  if (w == nullptr || !w->is_map()) throw InputError(file, "no weights map");
  std::vector<std::pair<std::string, double>> weights;
  for (const Node::Entry& e : w->entries()) {
    check_term(e);
    weights.emplace_back(e.key, finite_weight(e.value));
  }
  return reward_config_node(weights);
}

}  // namespace exo::study
