#include "report/limitations.h"

#include <cmath>

#include "core/conditions.h"
#include "report/report.h"
#include "report/text.h"

namespace exo::report {

namespace {

/* where each departure is documented (relative to the repository); docs/metrics.md links the same anchors, so the
   docs check (CTest docs_references) holds them to the headings */
constexpr const char* kPpoSettingsDoc = "docs/training.md#ppo-settings-1024--5-against-sb3s-2048--10-ppo_settings";
constexpr const char* kGailDetailsDoc = "docs/training.md#gail-details-that-change-results";
constexpr const char* kMetricsDoc = "docs/metrics.md";

/* metrics.json sections an evaluation writes, and what a report without one has not measured */
struct Evaluation {
  const char* key;
  const char* what;
};
constexpr Evaluation kEvaluations[] = {
    {"table2", "what the exoskeleton does for the patient (Table 2: metabolic cost, the exoskeleton's work, torque "
               "and saturation, symmetry, per-joint RMSE)"},
    {"robustness", "walks the policy never trained on (a longer walk, larger start perturbations, pushes)"},
};

std::string integer(std::int64_t v) { return std::to_string(v); }

std::string join(const std::vector<std::string>& words) {
  std::string s;
  for (const std::string& w : words) s += (s.empty() ? "" : ", ") + w;
  return s;
}

/* "what D scores" in the discriminator's own words (rl/discriminator.h) */
std::string scored(const std::string& input) {
  if (input == "state") return "D(s), the observation before the action";
  if (input == "next_state") return "D(s′), the observation the action led to";
  if (input == "transition") return "D(s, s′), both observations";
  return input;
}

LimitationItem seeds_item(const RunFacts& facts) {
  std::string s = "Training seeds: 1";
  if (facts.training && facts.training->training_seed)
    s += " (training.seed " + integer(*facts.training->training_seed) + ")";
  return {s + ". This report is one training run: nothing in it measures the spread over training seeds.", ""};
}

LimitationItem phase_item(const Node& metrics) {
  const PhaseShare p = phase_share(metrics);
  if (!std::isfinite(p.gap_pathological()) || !std::isfinite(p.gap_corrected()))
    return {"Time alignment against gait-cycle alignment: not computed, metrics.json lacks the mean MSE of the "
            "pathological or the corrected gait under comparison.time or comparison.gait_cycle.",
            kMetricsDoc};
  std::string s = "Time alignment also scores being in phase with the healthy reference: time-aligned MSE minus "
                  "gait-cycle MSE is " + fmt(p.gap_pathological()) + " for the pathological gait (" +
                  fmt(p.time_pathological) + " − " + fmt(p.cycle_pathological) + ") and " + fmt(p.gap_corrected()) +
                  " for the corrected one (" + fmt(p.time_corrected) + " − " + fmt(p.cycle_corrected) + ").";
  if (std::isfinite(p.share())) {
    s += " Of the time-aligned MSE's reduction, " + fmt(p.reduction()) + ", the fall of this difference accounts for " +
         fmt(p.gap_pathological() - p.gap_corrected()) + " (" + fmt(100 * p.share(), "%.0f") + " %).";
  } else {
    s += " The time-aligned MSE did not fall from pathological to corrected (" + fmt(p.reduction()) + ").";
  }
  return {s, kMetricsDoc};
}

std::vector<LimitationItem> not_measured_items(const Node& metrics, const RunFacts& facts) {
  std::vector<LimitationItem> out;
  const std::string alignment = alignment_of(metrics);
  const Node* compared = metrics.find_path("comparison." + alignment);
  for (const Condition& c : kConditionTable)
    if (compared == nullptr || compared->find(c.name) == nullptr)
      out.push_back({std::string("Not measured: the condition ") + c.name + " (" + c.description +
                         "); metrics.json has no comparison." + alignment + "." + c.name + ".",
                     ""});
  for (const Evaluation& e : kEvaluations)
    if (metrics.find(e.key) == nullptr)
      out.push_back({std::string("Not measured: ") + e.what + "; metrics.json has no " + e.key + ".", ""});
  const double skip = number_at(&metrics, "skip_initial"), window = number_at(&metrics, "window");
  if (std::isfinite(skip) && std::isfinite(window))
    out.push_back({"Every metric covers t = " + fmt(skip) + " … " + fmt(window) +
                       " s of each rollout (metrics.json skip_initial, window).",
                   kMetricsDoc});
  if (facts.model && facts.model->planar)
    out.push_back({"The model (" + facts.model->name + ") has " + integer(static_cast<std::int64_t>(
                       facts.model->coordinates.size())) + " degrees of freedom (" + join(facts.model->coordinates) +
                       "), every joint in the sagittal plane: motion out of that plane is neither simulated nor "
                       "measured.",
                   ""});
  return out;
}

}  // namespace

double PhaseShare::share() const {
  const double r = reduction();
  return r > 0 ? (gap_pathological() - gap_corrected()) / r : NAN;
}

PhaseShare phase_share(const Node& metrics) {
  PhaseShare p;
  p.time_pathological = number_at(&metrics, "comparison.time.pathological.mse.mean");
  p.cycle_pathological = number_at(&metrics, "comparison.gait_cycle.pathological.mse.mean");
  p.time_corrected = number_at(&metrics, "comparison.time.corrected.mse.mean");
  p.cycle_corrected = number_at(&metrics, "comparison.gait_cycle.corrected.mse.mean");
  return p;
}

std::vector<LimitationItem> training_departures(const TrainingFacts& t) {
  std::vector<LimitationItem> out;
  if (t.n_steps != t.reference_n_steps || t.epochs != t.reference_epochs)
    out.push_back({"Departure: the PPO rollout is " + integer(t.n_steps) + " steps × " + integer(t.envs) +
                       " environments with " + integer(t.epochs) + " epochs per update, against SB3's defaults of " +
                       integer(t.reference_n_steps) + " steps and " + integer(t.reference_epochs) +
                       " epochs; the paper gives neither.",
                   kPpoSettingsDoc});
  if (t.normalize_rewards)
    out.push_back({"Departure: rewards are normalised by the running SD of the return (SB3's norm_reward), which "
                   "the paper does not describe.",
                   kGailDetailsDoc});
  if (t.discriminator && t.discriminator_input != t.reference_discriminator_input)
    out.push_back({"Departure: the discriminator scores " + scored(t.discriminator_input) + ", against the paper's " +
                       "observation-only " + scored(t.reference_discriminator_input) + ".",
                   kGailDetailsDoc});
  return out;
}

std::vector<LimitationItem> limitation_items(const Node& metrics, const RunFacts& facts) {
  std::vector<LimitationItem> out{seeds_item(facts), phase_item(metrics)};
  if (facts.training) {
    const std::vector<LimitationItem> d = training_departures(*facts.training);
    out.push_back({"The training settings compared with the paper's (rollout length and epochs, reward "
                   "normalisation, the discriminator's input), read from " + facts.training->source + ": " +
                       (d.empty() ? "the run departs from none of them." : "the run departs from " +
                        std::to_string(d.size()) + (d.size() == 1 ? " of them." : " of them, below.")),
                   ""});
    out.insert(out.end(), d.begin(), d.end());
  }
  const std::vector<LimitationItem> n = not_measured_items(metrics, facts);
  out.insert(out.end(), n.begin(), n.end());
  return out;
}

std::vector<LimitationItem> study_limitation_items(const Node& summary) {
  std::vector<LimitationItem> out;
  const Node* configurations = summary.find("configurations");
  if (configurations == nullptr || !configurations->is_sequence()) return out;
  for (const Node& c : configurations->items()) {
    std::vector<std::string> seeds;
    if (const Node* s = c.find("seeds"); s && s->is_sequence())
      for (const Node& v : s->items()) seeds.push_back(v.text());
    const std::size_t n = seeds.size();
    out.push_back({"Training seeds of " + c.get_string("name", "?") + ": " + std::to_string(n) +
                       (n ? " (" + summary.get_string("seed_key", "seed") + " " + join(seeds) + ")" : "") + ".",
                   ""});
  }
  return out;
}

std::string limitations_html(const std::vector<LimitationItem>& items, const std::string& docs_root) {
  std::string h = "<h2 id=\"limitations\">Limitations</h2>\n<ul>\n";
  for (const LimitationItem& i : items) {
    h += "<li>" + html_escape(i.text);
    if (!i.doc.empty())
      h += docs_root.empty() ? " (" + html_escape(i.doc) + ")"
                             : " (<a href=\"" + html_escape(docs_root + i.doc) + "\">" + html_escape(i.doc) + "</a>)";
    h += "</li>\n";
  }
  return h + "</ul>\n";
}

std::string limitations_markdown(const std::vector<LimitationItem>& items, const std::string& docs_root) {
  std::string m = "\n## Limitations\n\n";
  for (const LimitationItem& i : items) {
    m += "- " + markdown_escape(i.text);
    if (!i.doc.empty())
      m += docs_root.empty() ? " (" + markdown_escape(i.doc) + ")"
                             : " ([" + markdown_escape(i.doc) + "](<" + docs_root + i.doc + ">))";
    m += "\n";
  }
  return m;
}

}  // namespace exo::report
