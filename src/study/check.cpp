#include "study/check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>

#include "core/error.h"
#include "env/exo_env.h"
#include "gait/closed_loop.h"
#include "io/yaml.h"
#include "model/model_spec.h"
#include "study/comparison.h"
#include "study/evaluation.h"
#include "study/sweep.h"
#include "study/expert.h"
#include "study/figures.h"
#include "study/subject.h"
#include "study/training.h"
#include "study/tuning.h"

namespace exo::study {

namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string list_of(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
  return s.empty() ? "none" : s;
}

/* One stage as its main sees it (pipeline::StageSpec, read from the resolved `stages` map). */
struct Stage {
  std::string name, cmd;
  const Node* node = nullptr;
  std::vector<std::string> config, inputs, outputs;

  /* the list node of a stage key (for positions), or the stage's node */
  const Node& key_node(const char* key) const {
    const Node* n = node->find(key);
    return n ? *n : *node;
  }
};

Stage read_stage(const std::string& name, const Node& n) {
  Stage s;
  s.name = name;
  s.node = &n;
  s.cmd = n.at("cmd").as_string();
  if (const Node* c = n.find("config")) s.config = c->as_string_vector();
  if (const Node* c = n.find("inputs")) s.inputs = c->as_string_vector();
  if (const Node* c = n.find("outputs")) s.outputs = c->as_string_vector();
  return s;
}

/* What every check of one config shares: the root, and the model file read once. */
class Checker {
 public:
  Checker(const Node& root, const std::string& base_dir) : root_(root), base_dir_(base_dir) {}

  void check_stage(const Stage& s) {
    if (s.cmd == "exo-tune")
      check_tune(s);
    else if (s.cmd == "exo-expert")
      check_expert(s);
    else if (s.cmd == "exo-train")
      check_train(s);
    else if (s.cmd == "exo-evaluate")
      check_evaluate(s);
    else if (s.cmd == "exo-metrics")
      check_metrics(s);
    else if (s.cmd == "exo-render")
      check_render(s);
    else if (s.cmd == "exo-sweep")
      check_sweep(s);
  }

 private:
  /* StageContext::section: a declared section or sub-path, present in the config */
  const Node& section(const Stage& s, const std::string& path) const {
    const Node* declaring = nullptr;
    const Node& list = s.key_node("config");
    for (std::size_t i = 0; i < s.config.size(); ++i)
      if (s.config[i] == path || path.rfind(s.config[i] + ".", 0) == 0)
        declaring = &list.items()[i];
    if (declaring == nullptr)
      list.fail(s.cmd + " reads \"" + path +
                "\": the stage does not declare it (config: " + list_of(s.config) + ")");
    const Node* n = root_.find_path(path);
    if (n == nullptr)
      declaring->fail("missing config section \"" + path + "\" (stage " + s.name + ")");
    return *n;
  }

  /* StageContext::section_key: the one declared section under `prefix` */
  std::string section_key(const Stage& s, const std::string& prefix) const {
    for (const std::string& c : s.config)
      if (c.rfind(prefix, 0) == 0) return c;
    s.key_node("config").fail(s.cmd + " needs one " + prefix +
                              "<run> section in the stage's config");
  }

  void require_input(const Stage& s, const Node& naming, const std::string& written) const {
    if (std::find(s.inputs.begin(), s.inputs.end(), written) == s.inputs.end())
      naming.fail("stage " + s.name + " does not declare this input (inputs: " + list_of(s.inputs) +
                  ")");
  }
  std::string input_with_extension(const Stage& s, const std::string& ext) const {
    for (const std::string& in : s.inputs)
      if (ends_with(in, ext)) return in;
    return "";
  }
  void require_output(const Stage& s, const std::string& what, bool found) const {
    if (!found)
      s.key_node("outputs").fail(s.cmd + " writes " + what + " (outputs: " + list_of(s.outputs) +
                                 ")");
  }
  bool has_output(const Stage& s, const std::string& name) const {
    return std::find(s.outputs.begin(), s.outputs.end(), name) != s.outputs.end();
  }
  bool has_output_ending(const Stage& s, const std::string& ext) const {
    return std::any_of(s.outputs.begin(), s.outputs.end(),
                       [&](const std::string& o) { return ends_with(o, ext); });
  }

  const model::ModelSpec& model() {
    if (!model_) model_ = load_model(root_, base_dir_);
    return *model_;
  }
  const sim::SimOptions& sim_options() {
    if (!sim_) sim_ = load_sim_options(root_);
    return *sim_;
  }
  double control_step() { return sim_options().control_step; }

  /* the named subject's model (load_subject_model), an error at `naming` (the key that names it)
     when the subjects section has no such subject; the scalings' muscle names are checked by
     model::apply_subject */
  model::ModelSpec subject_model(const Node& naming, const std::string& subject) {
    const Node* subjects = root_.find("subjects");
    if (subjects == nullptr || !subjects->is_map() || subjects->find(subject) == nullptr) {
      std::vector<std::string> known;
      if (subjects && subjects->is_map())
        for (const Node::Entry& e : subjects->entries()) known.push_back(e.key);
      naming.fail("no subject \"" + subject +
                  "\" in the subjects section (defined: " + list_of(known) + ")");
    }
    return apply_config_subject(model(), root_, subject);
  }
  /* the subject `value` that a section names with `key`, or by default (then the section itself is
   * the naming node) */
  model::ModelSpec named_subject(const Node& section, const std::string& key,
                                 const std::string& value) {
    const Node* n = section.is_map() ? section.find(key) : nullptr;
    return subject_model(n ? *n : section, value);
  }

  /* the controller's initial state (load_subject's find_init) */
  void check_initial_state(const model::ModelSpec& spec) {
    const std::string name = controller_initial_state(root_);
    if (model::find_initial_state(spec, name) == nullptr) {
      const Node* n = root_.find_path("controller.initial_state");
      if (n) n->fail("no initial state \"" + name + "\" in the model");
      throw InputError(root_.mark(), "controller.initial_state",
                       "no initial state \"" + name + "\" in the model");
    }
  }

  void check_policy_period(const Node& env_section, const env::ExoEnvOptions& o) {
    if (auto err = o.validate_for(control_step())) {
      const std::size_t colon = err->find(": ");
      const Node* at = colon == std::string::npos || !env_section.is_map()
                           ? nullptr
                           : env_section.find(err->substr(0, colon));
      if (at) at->fail(err->substr(colon + 2));
      env_section.fail(*err);
    }
  }

  void check_tune(const Stage& s) {
    const std::string key = section_key(s, "tuning.");
    const Node& t = section(s, key);
    const TuningConfig c = make_tuning_config(t, key.substr(7), 0);
    const model::ModelSpec spec = named_subject(t, "subject", c.subject);
    const control::ControllerSpec ctrl = gait::make_controller(spec, sim_options(), controller_variant(root_));
    check_free_parameters(t, ctrl.layout);
    check_initial_state(spec);
    /* the start gains, as exo-tune resolves them: start, else the first .par input, else
     * controller.params */
    if (!c.start.empty()) {
      (void)load_gains(ctrl.layout, config_path(base_dir_, c.start));
    } else if (input_with_extension(s, ".par").empty()) {
      const Node* params = root_.find_path("controller.params");
      if (params == nullptr)
        t.fail("no start gains: set " + key + ".start, a .par input of stage " + s.name +
               " or controller.params");
      (void)load_gains(ctrl.layout, config_path(base_dir_, params->as_string()));
    }
    require_output(s, "gains.par", has_output(s, "gains.par"));
    require_output(s, "tuning.h5", has_output(s, "tuning.h5"));
  }

  void check_expert(const Stage& s) {
    const std::string key = section_key(s, "expert.");
    const Node& e = section(s, key);
    const ExpertOptions o = make_expert_options(e, key.substr(7));
    const model::ModelSpec spec = named_subject(e, "subject", o.subject);
    check_initial_state(spec);
    if (!record_interval(o.rate, control_step())) {
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "expected a recording rate that divides the control rate %g Hz, got %g",
                    1 / control_step(), o.rate);
      const Node* r = e.is_map() ? e.find("rate") : nullptr;
      (r ? *r : e).fail(buf);
    }
    if (input_with_extension(s, ".par").empty())
      s.key_node("inputs").fail(
          "exo-expert needs a gains .par input (inputs: " + list_of(s.inputs) + ")");
    require_output(s, "one .h5 output", has_output_ending(s, ".h5"));
  }

  /* training.reward: sweep_best needs the sweep's selection as a declared input and a sweep that runs; the other
     checks then run on a stand-in weight */
  Node sweep_best_stand_in(const Stage& s, const Node& t) const {
    Node w = Node::make_map({}, "");
    if (t.get_string("reward", "") != kSweepBest) return w;
    const Node* sel = t.find("selection");
    if (sel == nullptr)
      t.at("reward").fail(std::string(kSweepBest) + " needs training.selection: the stage input with the sweep's "
                          "selected.json (sweep/selected.json)");
    require_input(s, *sel, sel->as_string());
    const Node* sweep = root_.find("sweep");
    if (sweep == nullptr || !make_sweep_options(*sweep).enabled)
      t.at("reward").fail(std::string(kSweepBest) + " needs a sweep, but sweep.enabled is false in this profile");
    w.set("disc", number_node(1));
    return w;
  }

  void check_sweep(const Stage& s) {
    const SweepOptions o = make_sweep_options(section(s, "sweep"));
    const Node& t = section(s, "training");
    const Node stand_in = reward_config_node({{"disc", 1}});
    const TrainingConfig c = make_training_config(t, 0, &stand_in);
    check_initial_state(named_subject(t, "subject", c.subject));
    const Node& ev = section(s, "evaluation");
    const EvaluationOptions e = make_evaluation_options(ev);
    const Node* env_node = t.find("env");
    check_policy_period(env_node ? *env_node : t, c.env);
    check_initial_state(named_subject(ev, "healthy_subject", e.healthy_subject));
    (void)named_subject(ev, "patient_subject", e.patient_subject);
    (void)make_metrics_options(section(s, "metrics"));
    for (const char* out : {"sweep.h5", "sweep.json", "selected.json"})
      require_output(s, out, has_output(s, out));
    if (!o.enabled) return;
    require_input(s, t.at("gains"), c.gains);
    require_input(s, t.at("expert"), c.expert);
    require_input(s, ev.at("healthy_gains"), e.healthy_gains);
    require_input(s, ev.at("patient_gains"), e.patient_gains);
  }

  void check_train(const Stage& s) {
    const Node& t = section(s, "training");
    const Node stand_in = sweep_best_stand_in(s, t);
    const TrainingConfig c = make_training_config(t, 0, stand_in.size() ? &stand_in : nullptr);
    const model::ModelSpec spec = named_subject(t, "subject", c.subject);
    check_initial_state(spec);
    const Node* env_node = t.find("env");
    check_policy_period(env_node ? *env_node : t, c.env);
    require_input(s, t.at("gains"), c.gains);
    require_input(s, t.at("expert"), c.expert);
    require_output(s, "one .ckpt output", has_output_ending(s, ".ckpt"));
    require_output(s, "one .csv output", has_output_ending(s, ".csv"));
    /* the expert observations are sampled at the expert stage's rate: the policy must act at that
     * period */
    const std::string producer = c.expert.substr(0, c.expert.find('/'));
    const Node* producer_node = root_.at("stages").find(producer);
    if (producer_node != nullptr && producer != c.expert) {
      const Stage p = read_stage(producer, *producer_node);
      if (p.cmd == "exo-expert") {
        const std::string key = section_key(p, "expert.");
        const double rate = make_expert_options(section(p, key), key.substr(7)).rate;
        if (std::abs(1 / rate - c.env.policy_period) > 1e-9) {
          char buf[240];
          std::snprintf(buf, sizeof buf,
                        "expected the period of the expert data, 1/%s.rate = %g s (stage %s "
                        "records at %g Hz), got %g",
                        key.c_str(), 1 / rate, producer.c_str(), rate, c.env.policy_period);
          const Node* pp =
              env_node && env_node->is_map() ? env_node->find("policy_period") : nullptr;
          (pp ? *pp : (env_node ? *env_node : t)).fail(buf);
        }
      }
    }
  }

  void check_evaluate(const Stage& s) {
    const Node& ev = section(s, "evaluation");
    const EvaluationOptions o = make_evaluation_options(ev);
    const Node& env_node = section(s, "training.env");
    check_policy_period(env_node, make_evaluation_env_options(env_node, o, ev));
    check_initial_state(named_subject(ev, "healthy_subject", o.healthy_subject));
    (void)named_subject(ev, "patient_subject", o.patient_subject);
    require_input(s, ev.at("healthy_gains"), o.healthy_gains);
    require_input(s, ev.at("patient_gains"), o.patient_gains);
    require_input(s, ev.at("policy"), o.policy);
    require_output(s, "one .h5 output (rollouts.h5)", has_output_ending(s, ".h5"));
  }

  /* the rollout duration of the evaluate stage that writes one of the stage's .h5 inputs (evaluation.duration),
     with that stage's name; nullopt when no input comes from an exo-evaluate stage */
  std::optional<std::pair<double, std::string>> evaluated_duration(const Stage& s) const {
    for (const std::string& in : s.inputs) {
      const std::string producer = in.substr(0, in.find('/'));
      const Node* p = ends_with(in, ".h5") ? root_.at("stages").find(producer) : nullptr;
      if (p == nullptr || producer == in) continue;
      const Stage e = read_stage(producer, *p);
      if (e.cmd == "exo-evaluate")
        return std::make_pair(make_evaluation_options(section(e, "evaluation")).duration, producer);
    }
    return std::nullopt;
  }

  /* skip_initial must leave some of the compared window: else every episode has no samples after it */
  void check_skip_initial(const Node& section_node, double skip_initial, double window,
                          const std::string& what) const {
    if (skip_initial < window) return;
    char buf[200];
    std::snprintf(buf, sizeof buf, "expected less than %s, %g s, got %g", what.c_str(), window, skip_initial);
    const Node* n = section_node.is_map() ? section_node.find("skip_initial") : nullptr;
    (n ? *n : section_node).fail(buf);
  }

  void check_metrics(const Stage& s) {
    const Node& m = section(s, "metrics");
    const MetricsOptions o = make_metrics_options(m);
    (void)model();
    const bool rollouts = std::any_of(s.inputs.begin(), s.inputs.end(), [](const std::string& in) {
      return in == "rollouts.h5" || ends_with(in, "/rollouts.h5");
    });
    if (!rollouts)
      s.key_node("inputs").fail(
          "exo-metrics reads an input named rollouts.h5 (inputs: " + list_of(s.inputs) + ")");
    require_output(s, "metrics.h5", has_output(s, "metrics.h5"));
    require_output(s, "metrics.json", has_output(s, "metrics.json"));
    if (o.window > 0) {
      check_skip_initial(m, o.skip_initial, o.window, "metrics.window");
    } else if (const auto d = evaluated_duration(s)) {
      check_skip_initial(m, o.skip_initial, d->first,
                         "the rollouts' duration (evaluation.duration of stage " + d->second + ")");
    }
  }

  void check_render(const Stage& s) {
    const Node& r = section(s, "render");
    FigureOptions fo;
    read_render_options(r, fo);
    (void)model();
    const std::vector<std::string>& made = figure_files();
    const Node& outs = s.key_node("outputs");
    for (std::size_t i = 0; i < s.outputs.size(); ++i)
      if (std::find(made.begin(), made.end(), s.outputs[i]) == made.end())
        (outs.is_sequence() ? outs.items()[i] : outs)
            .fail("not a figure exo-render makes (" + list_of(made) + ")");
    if (const auto d = evaluated_duration(s))
      check_skip_initial(r, fo.skip_initial, d->first,
                         "the rollouts' duration (evaluation.duration of stage " + d->second + ")");
  }

  const Node& root_;
  const std::string& base_dir_;
  std::optional<model::ModelSpec> model_;
  std::optional<sim::SimOptions> sim_;
};

/* The node at a key path as readers write it ("a.b[2].c"), or its nearest ancestor in the tree. */
const Node& nearest(const Node& root, const std::string& path) {
  const Node* n = &root;
  std::size_t i = 0;
  while (i < path.size()) {
    std::size_t j = path.find_first_of(".[", i);
    if (j == std::string::npos) j = path.size();
    const Node* next = nullptr;
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos) break;
      const std::string index = path.substr(i + 1, close - i - 1);
      char* end = nullptr;
      const unsigned long k = std::strtoul(index.c_str(), &end, 10);
      if (n->is_sequence() && !index.empty() && *end == '\0' && k < n->items().size())
        next = &n->items()[k];
      j = close + 1;
    } else if (n->is_map()) {
      next = n->find(path.substr(i, j - i));
    }
    if (next == nullptr) break;
    n = next;
    i = j < path.size() && path[j] == '.' ? j + 1 : j;
  }
  return *n;
}

}  // namespace

void check_config(const Node& root, const std::string& base_dir) {
  const Node* stages = root.find("stages");
  if (stages == nullptr || !stages->is_map()) return;
  Checker checker(root, base_dir);
  try {
    for (const Node::Entry& e : stages->entries()) checker.check_stage(read_stage(e.key, e.value));
  } catch (const InputError& e) {
    /* a mark that names its source is kept: a file's line:col, or a `--set key=value` argument
       (no line; its key's and value's nodes carry it), which is not to be blamed on the file */
    if (!e.mark().str().empty()) throw;
    /* a reader that names only a key path ("subjects.x", "controller.initial_state"): the position
       is the key's in this config, else its nearest ancestor's; the message keeps the reader's
       words */
    std::string what = e.what(), key = e.key();
    if (!e.mark().str().empty() && what.rfind(e.mark().str() + ": ", 0) == 0)
      what.erase(0, e.mark().str().size() + 2);
    if (key.empty() && what.find(": ") != std::string::npos) key = what.substr(0, what.find(": "));
    if (!key.empty() && what.rfind(key + ": ", 0) == 0) what.erase(0, key.size() + 2);
    const Node& at = nearest(root, key);
    SourceMark mark = at.mark();
    if (mark.str().empty()) mark = root.mark();
    if (mark.line == 0 && mark.file == root.mark().file) mark = SourceMark{mark.file, 1, 1};
    throw InputError(mark, key, what);
  }
}

}  // namespace exo::study
