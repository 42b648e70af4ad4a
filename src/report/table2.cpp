// Table 2 in the run report: what the exoskeleton does for the patient (metrics.json `table2`,
// exo-metrics), and which features carry the MSE and the standardised MSE (`feature_breakdown` at
// the table's alignment), as HTML and Markdown.
#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include "core/conditions.h"
#include "report/report.h"
#include "report/text.h"

namespace exo::report {

namespace {

/* readable labels of Table 2's figures (the exoskeleton's are "exo_<coordinate>_<figure>") */
const std::pair<const char*, const char*> kLabels[] = {
    {"metabolic_cost", "metabolic cost (muscles)"},
    {"cost_of_transport", "cost of transport (muscles)"},
    {"peak_grf_si", "peak GRF symmetry index"},
    {"step_length_r", "step length right"},
    {"step_length_l", "step length left"},
    {"step_length_si", "step length symmetry index"},
    {"stance_time_r", "stance time right"},
    {"stance_time_l", "stance time left"},
    {"stance_time_si", "stance time symmetry index"},
    {"rmse_pelvis_tilt", "gait-cycle RMSE vs healthy: pelvis tilt"},
    {"rmse_hip", "gait-cycle RMSE vs healthy: hip"},
    {"rmse_knee", "gait-cycle RMSE vs healthy: knee"},
    {"rmse_ankle", "gait-cycle RMSE vs healthy: ankle"},
    {"peak_knee_flexion_swing", "peak knee flexion in swing"},
    {"stride_length", "stride length"},
    {"stride_time", "stride time"},
    {"positive_work", "positive work per stride"},
    {"negative_work", "negative work per stride"},
    {"mean_abs_torque", "mean |torque|"},
    {"peak_abs_torque", "peak |torque|"},
    {"limit_fraction", "share of samples at the torque limit"},
};

std::string label_of(const std::string& key, const Node& coordinates) {
  std::string name = key, prefix;
  for (const Node& c : coordinates.items()) {
    const std::string p = "exo_" + c.text() + "_";
    if (key.rfind(p, 0) == 0) prefix = "exo " + c.text() + ": ", name = key.substr(p.size());
  }
  for (const auto& [k, label] : kLabels)
    if (name == k) return prefix + label;
  return prefix + name;
}

/* mean ± SD, with "(n=k)" where fewer than all rollouts gave a value */
std::string cell(const Node& condition, const std::string& key) {
  const Summary s = summary_at(&condition, key);
  const Node* rollouts = condition.find_path(key + ".rollouts");
  const std::size_t all = rollouts && rollouts->is_sequence() ? rollouts->items().size() : 0;
  const bool partial = std::isfinite(s.mean) && static_cast<std::size_t>(s.n) < all;
  return format_summary(s) + (partial ? " (n=" + std::to_string(s.n) + ")" : "");
}

/* rows: the figures of the first condition's map in their order; columns: the conditions present */
Table condition_table(const Node& by_condition, const Node* coordinates, const char* first_header) {
  Table t;
  t.header = {first_header};
  const Node* first = nullptr;
  for (const char* c : kConditions)
    if (const Node* n = by_condition.find(c)) {
      t.header.push_back(c);
      if (first == nullptr) first = n;
    }
  if (first == nullptr) return t;
  const Node none = Node::make_sequence({}, "");
  for (const auto& e : first->entries()) {
    const Node* u = e.value.find("units");
    std::string units = u && u->is_scalar() && u->text() != "1" ? " [" + u->text() + "]" : "";
    if (const auto star = units.find("N*m"); star != std::string::npos)
      units.replace(star, 3, "N·m");
    std::vector<std::string> row{label_of(e.key, coordinates ? *coordinates : none) + units};
    for (const char* c : kConditions)
      if (const Node* n = by_condition.find(c)) row.push_back(cell(*n, e.key));
    t.rows.push_back(row);
  }
  return t;
}

const char* const kTable2Notes =
    "Mean ± sample SD over rollouts. Metabolic cost: the model's metabolic power (muscles, Wang2012 incl. basal; "
    "the exoskeleton's energy is not in it) averaged over the comparison window / body mass (the C of the "
    "dissimilarity); cost of transport over the stride window (the gait measures'). Exoskeleton per driven joint: "
    "positive and negative work of torque × joint velocity per stride of that leg / body mass, mean and peak "
    "|torque| and the share of samples at the ± torque limit, all after skip_initial; a condition without an "
    "exoskeleton (healthy, pathological) has zero torque and shows 0. Symmetry index 200·|R − L|/(R + L). RMSE: "
    "the rollout's mean gait cycle against the healthy mean cycle, both legs pooled. n/a: not computable (a "
    "rollout without a stride after skip_initial, for example one that fell); (n=k): only k of the rollouts gave "
    "a value. Definitions: docs/metrics.md.";

const char* const kBreakdownNotes =
    "The MSE's terms per joint angle [rad²] and the standardised MSE's per full feature (z-scored q and qdot) at "
    "Table 1's alignment: each column's terms sum to its MSE and standardised MSE (up to rounding); the larger a "
    "term, the more that joint carries the change.";

constexpr const char* kTable2Title = "Table 2: what the exoskeleton does for the patient";

/* the section's parts, rendered by table2_html and table2_markdown */
struct Parts {
  std::string notes;  ///< kTable2Notes and the torque limit.
  Table table;
  std::string breakdown_title;  ///< empty: no breakdown at the alignment.
  Table breakdown;
};

/* the parts of metrics.json's Table 2 and its breakdown at `alignment`; nullopt without `table2` */
std::optional<Parts> parts_of(const Node& metrics, const std::string& alignment) {
  const Node* t = metrics.find_path("table2.conditions");
  if (t == nullptr || !t->is_map()) return std::nullopt;
  Parts p;
  p.notes = std::string(kTable2Notes) + " Torque limit ±" +
            fmt(number_at(&metrics, "table2.torque_limit"), "%g") + " N·m.";
  p.table = condition_table(*t, metrics.find_path("table2.exo_coordinates"), "measure");
  const Node* b = metrics.find_path("feature_breakdown." + alignment);
  if (b != nullptr && b->is_map()) {
    p.breakdown_title = "Which features carry the change (" + alignment + " alignment)";
    p.breakdown = condition_table(*b, nullptr, "term");
  }
  return p;
}

}  // namespace

std::string table2_html(const Node& metrics, const std::string& alignment) {
  const std::optional<Parts> p = parts_of(metrics, alignment);
  if (!p) return "";
  std::string h = std::string("<h2>") + kTable2Title + "</h2>\n<p>" + html_escape(p->notes) +
                  "</p>\n" + html_table(p->table);
  if (!p->breakdown_title.empty())
    h += "<h3>" + html_escape(p->breakdown_title) + "</h3>\n<p>" + html_escape(kBreakdownNotes) +
         "</p>\n" + html_table(p->breakdown);
  return h;
}

std::string table2_markdown(const Node& metrics, const std::string& alignment) {
  const std::optional<Parts> p = parts_of(metrics, alignment);
  if (!p) return "";
  std::string m = std::string("\n## ") + kTable2Title + "\n\n" + markdown_escape(p->notes) +
                  "\n\n" + md_table(p->table);
  if (!p->breakdown_title.empty())
    m += "\n### " + markdown_escape(p->breakdown_title) + "\n\n" +
         markdown_escape(kBreakdownNotes) + "\n\n" + md_table(p->breakdown);
  return m;
}

}  // namespace exo::report
