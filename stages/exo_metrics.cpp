// exo-metrics: every condition of the evaluation (rollouts.h5: /healthy, /pathological, /corrected) against the
// healthy reference — MSE, MAE and the dissimilarity under the time, gait-cycle and DTW alignments (definitions in
// src/metrics/comparison.h and the README), plus gait measures per condition — into metrics.h5 (per rollout and
// mean ± SD) and metrics.json.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "io/atomic_file.h"
#include "io/hdf5.h"
#include "io/trajectory.h"
#include "io/yaml.h"
#include "metrics/comparison.h"
#include "metrics/gait.h"
#include "model/model_spec.h"
#include "pipeline/progress.h"
#include "pipeline/stage.h"
#include "stages/metrics_common.h"

namespace {

using namespace exo;

metrics::Alignment parse_alignment(const Node& n) {
  const std::string& s = n.as_string();
  for (metrics::Alignment a : metrics::kAllAlignments) {
    if (s == metrics::to_string(a)) return a;
  }
  n.fail("expected one of time, gait_cycle, dtw, got " + n.describe());
}

metrics::GrfNormalisation parse_grf(const std::string& s) {
  if (s == "standardised") return metrics::GrfNormalisation::kStandardised;
  if (s == "newton") return metrics::GrfNormalisation::kNewton;
  return metrics::GrfNormalisation::kBodyWeight;
}

/* writes one value list per metric under `group`, with units and mean/sd/n attributes */
void write_named(io::H5Writer& w, const std::string& group, const std::vector<std::vector<metrics::NamedValue>>& rows,
                 const std::vector<metrics::NamedStat>& summary, Node& json) {
  for (std::size_t m = 0; m < summary.size(); ++m) {
    std::vector<double> v;
    for (const auto& r : rows) v.push_back(r[m].value);
    const std::string path = group + "/" + summary[m].name;
    w.write_vector(path, v, summary[m].units);
    w.set_attribute(path, "mean", summary[m].stat.mean);
    w.set_attribute(path, "sd", summary[m].stat.sd);
    w.set_attribute(path, "n", std::int64_t{summary[m].stat.n});
    Node entry = Node::make_map({}, "");
    entry.set("mean", number_node(summary[m].stat.mean));
    entry.set("sd", number_node(summary[m].stat.sd));
    entry.set("n", number_node(summary[m].stat.n));
    entry.set("missing", number_node(summary[m].stat.missing));
    entry.set("units", string_node(summary[m].units));
    Node values = Node::make_sequence({}, "");
    for (double x : v) values.push_back(number_node(x));
    entry.set("rollouts", values);
    json.set(summary[m].name, entry);
  }
}

std::string find_input(const pipeline::StageContext& ctx, const std::string& file_name) {
  for (const std::string& in : ctx.spec().inputs) {
    if (std::filesystem::path(in).filename() == file_name) return ctx.input(in);
  }
  throw InputError(ctx.config().file, "stage " + ctx.spec().name + " must declare an input named " + file_name);
}

}  // namespace

int main(int argc, char** argv) {
  return pipeline::run_stage_main(argc, argv, [](pipeline::StageContext& ctx) {
    const Node& cfg = ctx.section("metrics");
    const model::ModelSpec spec = model::make_model_spec(io::load_yaml_file(
        (std::filesystem::path(ctx.config().base_dir) / ctx.section("model").at("file").as_string()).string()));
    const double mass = model::total_mass(spec);

    metrics::ComparisonOptions copt;
    copt.body_mass = mass;
    copt.skip_initial = cfg.get_double("skip_initial", 2.0);
    copt.grf_normalisation = parse_grf(cfg.get_string("grf_normalisation", "body_weight"));
    copt.dtw.band_fraction = cfg.get_double("dtw_band", copt.dtw.band_fraction);
    const metrics::Alignment table_alignment =
        cfg.find("table_alignment") ? parse_alignment(cfg.at("table_alignment")) : metrics::Alignment::kTime;
    metrics::GaitOptions gopt;
    gopt.body_mass = mass;
    gopt.skip_initial = copt.skip_initial;

    const std::string rollouts_path = find_input(ctx, "rollouts.h5");
    const io::H5Reader reader(rollouts_path);
    std::vector<std::pair<std::string, std::vector<Trajectory>>> conditions;
    for (const char* c : stages::kConditions) {
      if (!reader.exists(std::string("/") + c)) continue;
      conditions.emplace_back(c, io::read_trajectories(reader, rollouts_path, std::string("/") + c));
    }
    if (conditions.empty() || conditions.front().first != "healthy") {
      throw InputError(rollouts_path, "expected a /healthy group of episodes (the reference)");
    }
    /* the fixed comparison window: metrics.window, else the evaluation's episode duration (rollouts.h5 /duration),
     * else the longest episode; a rollout that fell is held to it (metrics/comparison.h, "Falls") */
    double window = cfg.get_double("window", 0.0);
    if (!(window > 0) && reader.has_attribute("/", "duration")) window = reader.read_double_attribute("/", "duration");
    if (!(window > 0))
      for (const auto& [name, episodes] : conditions)
        for (const Trajectory& t : episodes)
          if (t.samples() > 0) window = std::max(window, t.time[t.samples() - 1] - t.time[0]);
    copt.window = window;
    /* the reference: the healthy rollouts that walked the whole window (a healthy fall is reported loudly) */
    std::vector<Trajectory> walked;
    Node excluded = Node::make_sequence({}, "");
    for (std::size_t k = 0; k < conditions.front().second.size(); ++k) {
      const Trajectory& t = conditions.front().second[k];
      if (t.fell)
        excluded.push_back(number_node(static_cast<double>(k)));
      else
        walked.push_back(t);
    }
    const std::size_t healthy_n = conditions.front().second.size();
    std::string reference_warning;
    if (walked.size() < healthy_n) {
      reference_warning = std::to_string(healthy_n - walked.size()) + " of " + std::to_string(healthy_n) +
                          " healthy rollouts FELL; the reference is the " + std::to_string(walked.size()) +
                          " that walked (the healthy gait must not fall: retune it)";
      std::fprintf(stderr, "exo-metrics: WARNING: %s\n", reference_warning.c_str());
    }
    if (walked.empty())
      throw std::runtime_error(rollouts_path + ": every healthy rollout fell; no reference to compare with");
    const metrics::Reference reference = metrics::make_reference(walked, copt);

    io::H5Writer w(ctx.output("metrics.h5"));
    w.set_provenance(ctx.provenance());
    w.set_attribute("/", "table_alignment", metrics::to_string(table_alignment));
    w.set_attribute("/", "body_mass", mass);
    w.set_attribute("/", "skip_initial", copt.skip_initial);
    Node json = Node::make_map({}, "");
    json.set("table_alignment", string_node(metrics::to_string(table_alignment)));
    json.set("body_mass", number_node(mass));
    json.set("skip_initial", number_node(copt.skip_initial));
    json.set("window", number_node(copt.window));
    json.set("fall_treatment", string_node(
        "every rollout is compared over [skip_initial, window]; a rollout that fell has its last state held to the "
        "end of the window (gait cycle: held rows tiled on the healthy mean cycle)"));
    Node ref_json = Node::make_map({}, "");
    ref_json.set("rollouts", number_node(static_cast<double>(walked.size())));
    ref_json.set("excluded_fallen", excluded);
    if (!reference_warning.empty()) ref_json.set("warning", string_node(reference_warning));
    json.set("reference", ref_json);
    w.set_attribute("/", "window", copt.window);
    w.set_attribute("/", "reference_rollouts", static_cast<std::int64_t>(walked.size()));
    Node falls = Node::make_map({}, "");
    for (const auto& [name, episodes] : conditions) {
      Node f = Node::make_map({}, "");
      Node which = Node::make_sequence({}, "");
      int k = 0;
      for (std::size_t e = 0; e < episodes.size(); ++e)
        if (episodes[e].fell) ++k, which.push_back(number_node(static_cast<double>(e)));
      f.set("falls", number_node(k));
      f.set("rollouts", number_node(static_cast<double>(episodes.size())));
      f.set("episodes", which);
      falls.set(name, f);
      w.set_attribute("/", name + "_falls", static_cast<std::int64_t>(k));
    }
    json.set("falls", falls);
    Node comparison = Node::make_map({}, "");
    pipeline::Progress progress("metrics", 3.0 * static_cast<double>(conditions.size()), "comparisons");
    double done = 0;
    for (metrics::Alignment a : metrics::kAllAlignments) {
      Node by_condition = Node::make_map({}, "");
      for (const auto& [name, episodes] : conditions) {
        ctx.throw_if_stopped();
        const metrics::ConditionComparison cc = metrics::compare_condition(reference, episodes, a);
        std::vector<std::vector<metrics::NamedValue>> rows;
        for (const auto& r : cc.rollouts) rows.push_back(r.named());
        Node entry = Node::make_map({}, "");
        write_named(w, std::string("/comparison/") + metrics::to_string(a) + "/" + name, rows, cc.summary, entry);
        by_condition.set(name, entry);
        progress.update(++done);
      }
      comparison.set(metrics::to_string(a), by_condition);
    }
    json.set("comparison", comparison);
    Node gait = Node::make_map({}, "");
    for (const auto& [name, episodes] : conditions) {
      const metrics::ConditionGait cg = metrics::compute_condition_gait(episodes, gopt);
      std::vector<std::vector<metrics::NamedValue>> rows;
      for (const auto& g : cg.rollouts) rows.push_back(g.named());
      Node entry = Node::make_map({}, "");
      write_named(w, "/gait/" + name, rows, cg.summary, entry);
      gait.set(name, entry);
      w.set_attribute("/gait/" + name, "rollouts", static_cast<std::int64_t>(episodes.size()));
    }
    json.set("gait", gait);
    progress.finish();
    w.commit();
    io::write_file_atomic(ctx.output("metrics.json"), to_json(json, 2) + "\n");

    /* the one-line summary: Table 1's corrected vs pathological */
    const Node* t = json.find_path(std::string("comparison.") + metrics::to_string(table_alignment));
    std::string line = std::string("Table 1 (") + metrics::to_string(table_alignment) + ")";
    for (const char* c : {"pathological", "corrected"}) {
      const Node* m = t ? t->find_path(std::string(c) + ".mse.mean") : nullptr;
      const Node* d = t ? t->find_path(std::string(c) + ".dissimilarity.mean") : nullptr;
      if (m && d) {
        line += std::string(", ") + c + " MSE " + m->text() + " dissimilarity " + d->text();
        ctx.add_figure(std::string(c) + "_mse", m->is_number() ? m->as_double() : NAN);
        ctx.add_figure(std::string(c) + "_dissimilarity", d->is_number() ? d->as_double() : NAN);
      }
    }
    ctx.set_summary_line(line);
  });
}
