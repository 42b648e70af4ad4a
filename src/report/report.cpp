#include "report/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string_view>

#include "core/conditions.h"
#include "report/text.h"

namespace exo::report {

namespace {





/* (label, key) pairs of the gait table */
const std::pair<const char*, const char*> kGaitRows[] = {
    {"walking speed", "walking_speed"},       {"stride time", "stride_time"},
    {"stride length", "stride_length"},       {"cadence", "cadence"},
    {"stance right", "stance_r"},             {"stance left", "stance_l"},
    {"cost of transport", "cost_of_transport"}, {"peak GRF right", "peak_grf_r"},
    {"peak GRF left", "peak_grf_l"},
};

std::string units_of(const Node& metrics, const std::string& path) {
  const Node* u = metrics.find_path(path + ".units");
  return u && u->is_scalar() ? u->text() : "";
}


/* "k/n" falls of a condition (metrics.json falls.<condition>), or "n/a" */
std::string falls_of(const Node& metrics, const std::string& condition) {
  const double k = number_at(&metrics, "falls." + condition + ".falls");
  const double n = number_at(&metrics, "falls." + condition + ".rollouts");
  if (!std::isfinite(k) || !std::isfinite(n)) return "n/a";
  return std::to_string(static_cast<int>(k)) + "/" + std::to_string(static_cast<int>(n));
}

/* a Table 1 row of a condition the paper does not report (healthy: the noise floor; the baseline) */
std::vector<std::string> unpublished_row(const Node& metrics, const std::string& condition, const std::string& label) {
  const Node* cond = metrics.find_path("comparison." + alignment_of(metrics) + "." + condition);
  std::vector<std::string> row{label, falls_of(metrics, condition)};
  for (const char* m : kTable1Metrics) {
    const Summary s = summary_at(cond, m);
    row.push_back(format_summary(s) + (s.n ? " (n=" + std::to_string(s.n) + ")" : ""));
    row.push_back("—");
  }
  return row;
}

Table table1(const ReportInputs& in) {
  Table t;
  t.header = {"condition", "falls",          "MSE (ours)",           "MSE (paper)", "MAE (ours)",
              "MAE (paper)", "dissimilarity (ours)", "dissimilarity (paper)"};
  if (in.metrics.find_path("comparison." + alignment_of(in.metrics) + ".healthy"))
    t.rows.push_back(unpublished_row(in.metrics, "healthy", "healthy (the noise floor: healthy against itself)"));
  for (const Table1Row& r : make_table1(in.metrics)) {
    std::vector<std::string> row{r.condition, falls_of(in.metrics, r.condition)};
    for (std::size_t m = 0; m < 3; ++m) {
      row.push_back(format_summary(r.ours[m]) + (r.ours[m].n ? " (n=" + std::to_string(r.ours[m].n) + ")" : ""));
      row.push_back(format_summary(r.paper[m]));
    }
    t.rows.push_back(row);
  }
  const auto rows = make_table1(in.metrics);
  if (rows.size() == 2) {
    std::vector<std::string> row{"change patho → corrected", ""};
    for (std::size_t m = 0; m < 3; ++m) {
      row.push_back(fmt(relative_change(rows[0].ours[m].mean, rows[1].ours[m].mean), "%+.1f %%"));
      row.push_back(fmt(relative_change(rows[0].paper[m].mean, rows[1].paper[m].mean), "%+.1f %%"));
    }
    t.rows.push_back(row);
  }
  if (in.metrics.find_path("comparison." + alignment_of(in.metrics) + ".pd_tracking"))
    t.rows.push_back(unpublished_row(in.metrics, "pd_tracking", "pd_tracking (non-learning baseline; not in the paper)"));
  return t;
}

Table alignments_table(const ReportInputs& in) {
  Table t;
  t.header = {"alignment", "condition", "MSE [rad²]", "MAE [rad]", "metabolic |Δ| [W/kg]", "trunk vel. MSE",
              "GRF MSE", "standardised MSE", "dissimilarity"};
  const char* metrics[] = {"mse", "mae", "metabolic_difference", "trunk_velocity_mse", "grf_mse",
                           "standardised_mse", "dissimilarity"};
  const Node* comparison = in.metrics.find("comparison");
  if (comparison == nullptr || !comparison->is_map()) return t;
  for (const auto& a : comparison->entries()) {
    for (const char* c : kConditions) {
      const Node* cond = a.value.find(c);
      if (cond == nullptr) continue;
      std::vector<std::string> row{a.key, c};
      for (const char* m : metrics) row.push_back(format_summary(summary_at(cond, m)));
      t.rows.push_back(row);
    }
  }
  return t;
}

Table gait_table(const ReportInputs& in) {
  Table t;
  t.header = {"measure"};
  const Node* gait = in.metrics.find("gait");
  if (gait == nullptr || !gait->is_map()) return t;
  for (const char* c : kConditions) {
    if (gait->find(c)) t.header.push_back(c);
  }
  {
    std::vector<std::string> row{"falls"};
    for (const char* c : kConditions)
      if (gait->find(c)) row.push_back(falls_of(in.metrics, c));
    t.rows.push_back(row);
  }
  for (const auto& [label, key] : kGaitRows) {
    std::string units;
    std::vector<std::string> row;
    for (const char* c : kConditions) {
      const Node* cond = gait->find(c);
      if (cond == nullptr) continue;
      row.push_back(format_summary(summary_at(cond, key)));
      if (units.empty()) units = units_of(*cond, key);
    }
    row.insert(row.begin(), std::string(label) + (units.empty() ? "" : " [" + units + "]"));
    t.rows.push_back(row);
  }
  return t;
}



const char* kDefinitions =
    "MSE and MAE: joint angles [rad] summed over the 7 joint features and averaged over aligned samples; "
    "dissimilarity = |metabolic cost difference| [W/kg] + trunk-velocity MSE [(m/s)²] + GRF MSE [BW²] + "
    "standardised MSE of the full joint trajectories (z-scored with the healthy data); mean ± sample SD over "
    "rollouts. Exact definitions: docs/metrics.md and src/metrics/comparison.h.";



/* "healthy blue, pathological orange, ...": every condition's colour in the figures */
std::string condition_colours() {
  std::string s;
  for (std::size_t i = 0; i < kConditions.size(); ++i)
    s += std::string(i ? ", " : "") + kConditions[i] + " " + condition_colour(i).name;
  return s;
}

/* the reference's warning (a healthy rollout fell), or empty */
std::string reference_warning(const Node& metrics) {
  const Node* w = metrics.find_path("reference.warning");
  return w && w->is_scalar() ? w->text() : "";
}

}  // namespace

double relative_change(double pathological, double corrected) {
  if (!std::isfinite(pathological) || !std::isfinite(corrected) || pathological == 0) return NAN;
  return (corrected - pathological) / pathological * 100.0;
}

std::vector<Table1Row> make_table1(const Node& metrics, const PaperTable1& paper) {
  const Node* t = metrics.find_path("comparison." + alignment_of(metrics));
  std::vector<Table1Row> rows;
  for (const char* c : {"pathological", "corrected"}) {
    Table1Row r;
    r.condition = c;
    const Node* cond = t ? t->find(c) : nullptr;
    for (std::size_t m = 0; m < 3; ++m) {
      r.ours[m] = cond ? summary_at(cond, kTable1Metrics[m]) : Summary{NAN, NAN, 0};
    }
    r.paper = r.condition == "pathological" ? paper.pathological : paper.corrected;
    rows.push_back(r);
  }
  return rows;
}

std::string format_summary(const Summary& s) {
  if (!std::isfinite(s.mean)) return "n/a";
  return fmt(s.mean) + " ± " + fmt(s.sd, "%.2g");
}

std::string markdown_escape(const std::string& s) {
  std::string o;
  std::size_t digits = 0;  // leading digits: "1." would start an ordered list
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (i == digits && c >= '0' && c <= '9') ++digits;
    /* '#', '-', '+' and "<digits>." are block markers only where the text starts (line breaks are gone) */
    const bool starts_block = (i == 0 && (c == '#' || c == '-' || c == '+')) || (c == '.' && i == digits && i > 0);
    if (c == '\n' || c == '\r') {
      o += ' ';
    } else if (c == '&' || c == '<' || c == '>') {
      o += c == '&' ? "&amp;" : c == '<' ? "&lt;" : "&gt;";
    } else if (starts_block || std::string_view("\\`*_{}[]()!|~").find(c) != std::string_view::npos) {
      o += '\\';
      o += c;
    } else {
      o += c;
    }
  }
  return o;
}

std::string markdown_code_block(const std::string& text, const std::string& info) {
  std::size_t longest = 0, run = 0;
  for (char c : text) longest = std::max(longest, run = c == '`' ? run + 1 : 0);
  const std::string fence(std::max<std::size_t>(3, longest + 1), '`');
  return fence + info + "\n" + text + (text.empty() || text.back() == '\n' ? "" : "\n") + fence + "\n";
}

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&#39;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string render_html(const ReportInputs& in) {
  std::string h =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" + html_escape(in.title) +
      "</title>\n<style>body{font-family:sans-serif;max-width:1200px;margin:2em auto;padding:0 1em;color:#222}"
      "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:4px 8px;text-align:right}"
      "th{background:#eee}td:first-child,th:first-child{text-align:left}.stale{background:#fdd;border:2px solid "
      "#c00;padding:1em;font-weight:bold}figure{margin:1em 0}img{max-width:100%}pre{background:#f6f6f6;"
      "padding:1em;overflow:auto;font-size:85%}.meta{color:#555}</style></head><body>\n";
  h += "<h1>" + html_escape(in.title) + "</h1>\n";
  h += "<p class=\"meta\">profile <b>" + html_escape(in.profile) + "</b> · built " + html_escape(in.created) +
       " · git " + html_escape(in.git_revision) + " · config " + html_escape(in.config_hash.substr(0, 12)) +
       "</p>\n";
  h += kStaleMarker;
  h += "\n";
  if (!in.stale.empty()) {
    h += "<div class=\"stale\" id=\"stale\">STALE: this report is older than its inputs.<ul>";
    for (const auto& r : in.stale) h += "<li>" + html_escape(r) + "</li>";
    h += "</ul>Rerun <code>make pipeline</code> to bring it up to date.</div>\n";
  }
  if (const std::string w = reference_warning(in.metrics); !w.empty())
    h += "<div class=\"stale\" id=\"reference-warning\">HEALTHY REFERENCE: " + html_escape(w) + "</div>\n";
  h += "<h2>Table 1</h2>\n<p>Alignment: <b>" + html_escape(alignment_of(in.metrics)) + "</b>. " +
       html_escape(kDefinitions) + "</p>\n<p>" + html_escape(kFallTreatment) + " " + html_escape(kCadenceNote) +
       "</p>\n" + html_table(table1(in));
  if (const std::string v = baseline_verdict(in.metrics); !v.empty()) h += "<p><b>" + html_escape(v) + "</b></p>\n";
  h += table2_html(in.metrics, alignment_of(in.metrics));
  h += robustness_html(in.metrics);
  h += "<h2>All alignments and dissimilarity terms</h2>\n" + html_table(alignments_table(in));
  h += "<h2>Gait measures</h2>\n" + html_table(gait_table(in));
  if (!in.sweep.is_null()) h += sweep_html(in.sweep);
  h += "<h2>Figures</h2>\n";
  if (in.figures.empty()) h += "<p>No figures in this run.</p>\n";
  for (const Figure& f : in.figures) {
    h += "<figure><img alt=\"" + html_escape(f.name) + "\" src=\"data:" + f.mime + ";base64," +
         f.bytes /* already base64 */ + "\"><figcaption>" + html_escape(f.caption) + " <i>(" +
         html_escape(f.source) + ")</i></figcaption></figure>\n";
  }
  h += limitations_html(limitation_items(in.metrics, in.facts), in.facts.docs_root);
  h += "<h2>Provenance</h2>\n<table><tr><th>item</th><th>value</th></tr>";
  h += "<tr><td>git revision</td><td>" + html_escape(in.git_revision) + "</td></tr>";
  h += "<tr><td>seed (report stage)</td><td>" + std::to_string(in.seed) + "</td></tr>";
  for (const auto& [k, v] : in.input_hashes) {
    h += "<tr><td>" + html_escape(k) + "</td><td><code>" + html_escape(v) + "</code></td></tr>";
  }
  h += "</table>\n";
  if (!in.stages.empty()) {
    h += "<h3>Stages</h3><table><tr><th>stage</th><th>state</th></tr>";
    for (const auto& [k, v] : in.stages) h += "<tr><td>" + html_escape(k) + "</td><td>" + html_escape(v) + "</td></tr>";
    h += "</table>\n";
  }
  h += "<h3>Resolved configuration</h3><pre>" + html_escape(in.config_yaml) + "</pre>\n</body></html>\n";
  return h;
}

std::string render_markdown(const ReportInputs& in) {
  const auto e = markdown_escape;  // every text that comes from a config, a file or a tree goes in as literal text
  std::string m = "# " + e(in.title) + "\n\nProfile **" + e(in.profile) + "**, built " + e(in.created) + ", git " +
                  e(in.git_revision) + ", config " + e(in.config_hash.substr(0, 12)) + ".\n\n";
  if (!in.stale.empty()) {
    m += "> **STALE**: this report is older than its inputs:\n";
    for (const auto& r : in.stale) m += "> - " + e(r) + "\n";
    m += "\n";
  }
  if (const std::string w = reference_warning(in.metrics); !w.empty()) m += "> **HEALTHY REFERENCE**: " + e(w) + "\n\n";
  m += "## Table 1\n\nAlignment: **" + alignment_of(in.metrics) + "**. " + kDefinitions + "\n\n" +
       kFallTreatment + " " + kCadenceNote + "\n\n" + md_table(table1(in));
  if (const std::string v = baseline_verdict(in.metrics); !v.empty()) m += "\n**" + markdown_escape(v) + "**\n";
  m += table2_markdown(in.metrics, alignment_of(in.metrics));
  m += robustness_markdown(in.metrics);
  m += "\n## All alignments and dissimilarity terms\n\n" + md_table(alignments_table(in));
  m += "\n## Gait measures\n\n" + md_table(gait_table(in));
  if (!in.sweep.is_null()) m += sweep_markdown(in.sweep);
  m += "\n## Figures\n\n";
  for (const Figure& f : in.figures)
    m += "![" + e(f.name) + "](<" + html_escape(f.source) + ">)\n\n" + e(f.caption) + "\n\n";
  m += limitations_markdown(limitation_items(in.metrics, in.facts), in.facts.docs_root) + "\n";
  m += "## Provenance\n\n| item | value |\n|---|---|\n| git revision | " + e(in.git_revision) + " |\n";
  for (const auto& [k, v] : in.input_hashes) m += "| " + e(k) + " | " + e(v) + " |\n";
  m += "\n" + markdown_code_block(in.config_yaml, "yaml");
  return m;
}

void check_metrics(const Node& metrics) {
  if (!metrics.is_map()) metrics.fail("expected exo-metrics' metrics (a map), got " + metrics.describe());
  const Node& alignment = metrics.at("table_alignment");
  if (!alignment.is_scalar() || !alignment.quoted()) alignment.fail("expected a string, got " + alignment.describe());
  const Node& comparison = metrics.at("comparison");
  if (!comparison.is_map()) comparison.fail("expected a map, got " + comparison.describe());
  for (const char* section : {"falls", "gait"}) {
    const Node& n = metrics.at(section);
    if (!n.is_map()) n.fail("expected a map, got " + n.describe());
  }
  const Node& table = comparison.at(alignment.text());
  for (const auto& e : comparison.entries())  // the table's alignment among them
    if (!e.value.is_map()) e.value.fail("expected a map, got " + e.value.describe());
  for (const auto& e : table.entries())
    if (!e.value.is_map()) e.value.fail("expected a map of metrics, got " + e.value.describe());
  /* Table 2 and the feature breakdown (absent from metrics of older builds): maps of conditions' maps */
  const auto check_conditions = [](const Node& n) {
    if (!n.is_map()) n.fail("expected a map of conditions, got " + n.describe());
    for (const auto& e : n.entries())
      if (!e.value.is_map()) e.value.fail("expected a map of metrics, got " + e.value.describe());
  };
  if (const Node* t2 = metrics.find("table2")) {
    if (!t2->is_map()) t2->fail("expected a map, got " + t2->describe());
    check_conditions(t2->at("conditions"));
  }
  if (const Node* b = metrics.find("feature_breakdown")) {
    if (!b->is_map()) b->fail("expected a map of alignments, got " + b->describe());
    for (const auto& e : b->entries()) check_conditions(e.value);
  }
}

void check_figure(const Figure& f, const std::string& path) {
  static constexpr char kPng[] = "\x89PNG\r\n\x1a\n";
  if (f.mime == "image/png") {
    if (f.bytes.compare(0, 8, kPng, 8) != 0) throw InputError(path, "not a PNG file (no PNG signature)");
  } else if (f.mime == "image/svg+xml") {
    if (f.bytes.find("<svg") == std::string::npos) throw InputError(path, "not an SVG file (no <svg> element)");
  } else {
    throw InputError(path, "a figure must be a PNG or an SVG");
  }
}

std::string figure_caption(const std::string& name) {
  if (name.rfind("figure1", 0) == 0) {
    return "Figure 1: one stride of (a) the healthy, (b) the pathological and (c) the corrected gait (OSMesa).";
  }
  if (name.rfind("figure2", 0) == 0) {
    return "Figure 2: hip, knee and ankle angles (both legs) and pelvis tilt over the gait cycle; each line is the mean "
           "over rollouts, its shaded band ± 1 SD over rollouts (the title gives the largest SD; where the rollouts "
           "agree the band is narrower than the line); " + condition_colours() + ".";
  }
  if (name.rfind("training", 0) == 0)
    return "Training curves from the training log (log.csv) over environment steps: the episode return of the reward "
           "optimised and the episode length; where the reward has a discriminator term, the discriminator's "
           "accuracy (the fraction of expert and of policy samples it classifies correctly), its loss, its mean "
           "output D on expert and on policy samples (1: expert) and the gradient-penalty term of its loss; and the "
           "PPO gradient norm before clipping. Where the accuracy is near 0.99 on both classes, the discriminator "
           "separates expert and policy states almost perfectly; the reward it gives, −log(1 − D), is a function of "
           "D's log-odds and still varies with them, so it stays informative.";
  if (name.rfind("sweep", 0) == 0) {
    return "Reward-weight sweep: each point's validation dissimilarity (corrected vs healthy), mean ± SD over "
           "training seeds, best first, labelled by its weights (v = w_v, g = w_grf, l = w_limit, d = w_disc); the "
           "dashed line is the pathological gait's dissimilarity, the circle marks the selected point and the square "
           "the paper's weights.";
  }
  return name;
}

}  // namespace exo::report
