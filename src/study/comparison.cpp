#include "study/comparison.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "core/conditions.h"
#include "core/error.h"
#include "core/field_io.h"
#include "core/progress.h"
#include "io/hdf5.h"
#include "io/trajectory.h"
#include "metrics/gait.h"
#include "metrics/patient_outcomes.h"

namespace exo::study {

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
    entry.set("mean", exact_number_node(summary[m].stat.mean));
    entry.set("sd", exact_number_node(summary[m].stat.sd));
    entry.set("n", exact_number_node(summary[m].stat.n));
    entry.set("missing", exact_number_node(summary[m].stat.missing));
    entry.set("units", string_node(summary[m].units));
    Node values = Node::make_sequence({}, "");
    for (double x : v) values.push_back(exact_number_node(x));
    entry.set("rollouts", values);
    json.set(summary[m].name, entry);
  }
}

namespace {

/* Table 2 of every condition under /table2 and json `table2`, from the conditions' gait measures and their
 * time-aligned comparisons (the metabolic cost C) */
void write_table2(io::H5Writer& w, const std::vector<std::pair<std::string, std::vector<Trajectory>>>& conditions,
                  const std::vector<metrics::ConditionGait>& gait,
                  const std::vector<metrics::ConditionComparison>& time_aligned, const std::vector<Trajectory>& walked,
                  const metrics::PatientOptions& popt, Node& json) {
  const metrics::CycleReference reference = metrics::make_cycle_reference(walked, popt.gait);
  Node table = Node::make_map({}, "");
  table.set("torque_limit", exact_number_node(popt.torque_limit));
  table.set("limit_tolerance", exact_number_node(popt.limit_tolerance));
  Node coordinates = Node::make_sequence({}, "");
  for (const std::string& c : popt.exo_coordinates) coordinates.push_back(string_node(c));
  table.set("exo_coordinates", coordinates);
  Node by_condition = Node::make_map({}, "");
  for (std::size_t c = 0; c < conditions.size(); ++c) {
    std::vector<std::vector<metrics::NamedValue>> rows;
    for (std::size_t k = 0; k < conditions[c].second.size(); ++k)
      rows.push_back(metrics::compute_patient_outcomes(conditions[c].second[k], gait[c].rollouts[k],
                                                       time_aligned[c].rollouts[k].metabolic_cost, reference, popt)
                         .named(popt));
    Node entry = Node::make_map({}, "");
    write_named(w, "/table2/" + conditions[c].first, rows, metrics::summarise(rows), entry);
    by_condition.set(conditions[c].first, entry);
  }
  table.set("conditions", by_condition);
  w.set_attribute("/table2", "torque_limit", popt.torque_limit);
  json.set("table2", table);
}

/* the per-feature MSE and standardised-MSE terms of one condition under one alignment */
Node write_breakdown(io::H5Writer& w, const std::string& group, const metrics::ConditionComparison& cc,
                     const metrics::ComparisonOptions& copt) {
  std::vector<std::vector<metrics::NamedValue>> rows;
  for (const auto& r : cc.rollouts) rows.push_back(metrics::feature_breakdown(r, copt));
  Node entry = Node::make_map({}, "");
  write_named(w, group, rows, metrics::summarise(rows), entry);
  return entry;
}

}  // namespace

const std::vector<std::string>& metrics_option_keys() { return declared_keys<MetricsOptions>(); }

MetricsOptions make_metrics_options(const Node& section) {
  MetricsOptions o;
  read_fields(section, o);
  return o;
}

metrics::ComparisonOptions comparison_options(const model::ModelSpec& spec, const MetricsOptions& options,
                                              double window) {
  metrics::ComparisonOptions copt;
  copt.body_mass = model::total_mass(spec);
  copt.skip_initial = options.skip_initial;
  copt.grf_normalisation = options.grf_normalisation;
  copt.dtw.band_fraction = options.dtw_band;
  copt.window = window;
  return copt;
}

Node compare_rollouts(const model::ModelSpec& spec, const std::string& rollouts_path, const MetricsOptions& options,
                      const std::string& h5_path, const io::Provenance& provenance,
                      const std::function<bool()>& stop) {
  const double mass = model::total_mass(spec);
  metrics::ComparisonOptions copt = comparison_options(spec, options, 0);
  const metrics::Alignment table_alignment = options.table_alignment;
  metrics::GaitOptions gopt;
  gopt.body_mass = mass;
  gopt.skip_initial = copt.skip_initial;

  const io::H5Reader reader(rollouts_path);
  std::vector<std::pair<std::string, std::vector<Trajectory>>> conditions;
  for (const char* c : kConditions) {
    if (!reader.exists(std::string("/") + c)) continue;
    conditions.emplace_back(c, io::read_trajectories(reader, rollouts_path, std::string("/") + c));
  }
  if (conditions.empty() || conditions.front().first != "healthy") {
    throw InputError(rollouts_path, "expected a /healthy group of episodes (the reference)");
  }
  double window = options.window;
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
      excluded.push_back(exact_number_node(static_cast<double>(k)));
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

  io::H5Writer w(h5_path);
  w.set_provenance(provenance);
  w.set_attribute("/", "table_alignment", metrics::to_string(table_alignment));
  w.set_attribute("/", "body_mass", mass);
  w.set_attribute("/", "skip_initial", copt.skip_initial);
  Node json = Node::make_map({}, "");
  json.set("table_alignment", string_node(metrics::to_string(table_alignment)));
  json.set("body_mass", exact_number_node(mass));
  json.set("skip_initial", exact_number_node(copt.skip_initial));
  json.set("window", exact_number_node(copt.window));
  json.set("fall_treatment", string_node(
      "every rollout is compared over [skip_initial, window]; a rollout that fell has its last state held to the "
      "end of the window (gait cycle: held rows tiled on the healthy mean cycle)"));
  Node ref_json = Node::make_map({}, "");
  ref_json.set("rollouts", exact_number_node(static_cast<double>(walked.size())));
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
      if (episodes[e].fell) ++k, which.push_back(exact_number_node(static_cast<double>(e)));
    f.set("falls", exact_number_node(k));
    f.set("rollouts", exact_number_node(static_cast<double>(episodes.size())));
    f.set("episodes", which);
    falls.set(name, f);
    w.set_attribute("/", name + "_falls", static_cast<std::int64_t>(k));
  }
  json.set("falls", falls);
  Node comparison = Node::make_map({}, ""), breakdown = Node::make_map({}, "");
  std::vector<metrics::ConditionComparison> time_aligned;
  Progress progress("metrics", 3.0 * static_cast<double>(conditions.size()), "comparisons");
  double done = 0;
  for (metrics::Alignment a : metrics::kAllAlignments) {
    Node by_condition = Node::make_map({}, ""), breakdown_by_condition = Node::make_map({}, "");
    for (const auto& [name, episodes] : conditions) {
      if (stop && stop()) throw StopRequested();
      const metrics::ConditionComparison cc = metrics::compare_condition(reference, episodes, a);
      std::vector<std::vector<metrics::NamedValue>> rows;
      for (const auto& r : cc.rollouts) rows.push_back(r.named());
      Node entry = Node::make_map({}, "");
      write_named(w, std::string("/comparison/") + metrics::to_string(a) + "/" + name, rows, cc.summary, entry);
      by_condition.set(name, entry);
      breakdown_by_condition.set(
          name, write_breakdown(w, std::string("/feature_breakdown/") + metrics::to_string(a) + "/" + name, cc, copt));
      if (a == metrics::Alignment::kTime) time_aligned.push_back(cc);
      progress.update(++done);
    }
    comparison.set(metrics::to_string(a), by_condition);
    breakdown.set(metrics::to_string(a), breakdown_by_condition);
  }
  json.set("comparison", comparison);
  Node gait = Node::make_map({}, "");
  std::vector<metrics::ConditionGait> gaits;
  for (const auto& [name, episodes] : conditions) {
    const metrics::ConditionGait& cg = gaits.emplace_back(metrics::compute_condition_gait(episodes, gopt));
    std::vector<std::vector<metrics::NamedValue>> rows;
    for (const auto& g : cg.rollouts) rows.push_back(g.named());
    Node entry = Node::make_map({}, "");
    write_named(w, "/gait/" + name, rows, cg.summary, entry);
    gait.set(name, entry);
    w.set_attribute("/gait/" + name, "rollouts", static_cast<std::int64_t>(episodes.size()));
  }
  json.set("gait", gait);
  json.set("feature_breakdown", breakdown);
  metrics::PatientOptions popt;
  popt.gait = gopt;
  popt.exo_coordinates.assign(sim::kExoCoordinateNames.begin(), sim::kExoCoordinateNames.end());
  popt.torque_limit = options.exo_torque_limit;
  write_table2(w, conditions, gaits, time_aligned, walked, popt, json);
  progress.finish();
  w.commit();
  return json;
}

}  // namespace exo::study
