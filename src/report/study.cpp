#include "report/study.h"

#include <cmath>
#include <cstdio>

#include "core/conditions.h"
#include "report/statistics.h"
#include "report/text.h"

namespace exo::report {


namespace {

/* mean ± sample SD of the finite values */
Node stat_node(const std::vector<double>& v) {
  double sum = 0;
  int n = 0;
  for (double x : v)
    if (std::isfinite(x)) sum += x, ++n;
  const double mean = n ? sum / n : NAN;
  double ss = 0;
  bool all_equal = true;  // the same value every seed (healthy, pathological): SD exactly 0, not rounding noise
  for (double x : v)
    if (std::isfinite(x)) ss += (x - mean) * (x - mean), all_equal = all_equal && x == v.front();
  if (all_equal) ss = 0;
  Node s = Node::make_map({}, "");
  s.set("mean", number_node(mean));
  s.set("sd", number_node(n > 1 ? std::sqrt(ss / (n - 1)) : (n == 1 ? 0.0 : NAN)));
  s.set("n", number_node(n));
  return s;
}

Summary summary_of(const Node* n) {
  return {number_at(n, "mean"), number_at(n, "sd"), static_cast<int>(std::isfinite(number_at(n, "n")) ? number_at(n, "n") : 0)};
}

const char* kStudyAlignments[] = {"time", "gait_cycle", "dtw"};

/* the per-rollout scores of a condition's metric, runs × rollouts (a run without them is left out) */
ScoreMatrix scores_of(const std::vector<const StudyRun*>& runs, const std::string& path) {
  ScoreMatrix m;
  for (const StudyRun* r : runs) {
    const Node* v = r->metrics.find_path(path + ".rollouts");
    if (v == nullptr || !v->is_sequence()) continue;
    std::vector<double> row;
    for (const Node& x : v->items()) row.push_back(x.is_number() ? x.as_double() : NAN);
    if (!m.empty() && row.size() != m.front().size()) continue;  // other evaluation seeds: not comparable
    m.push_back(std::move(row));
  }
  return m;
}

/* {value, ci: [low, high]} */
Node estimate_node(double value, const Interval& ci) {
  Node n = Node::make_map({}, "");
  n.set("value", number_node(value));
  Node c = Node::make_sequence({}, "");
  c.push_back(number_node(ci.low));
  c.push_back(number_node(ci.high));
  n.set("ci", c);
  return n;
}

Node iqm_node(const ScoreMatrix& m, Rng& rng) {
  const auto stat = [](const std::vector<ScoreMatrix>& s) { return interquartile_mean(s[0]); };
  return estimate_node(interquartile_mean(m), stratified_bootstrap({&m}, stat, kBootstrapReps, kConfidence, rng));
}

Node improvement_node(const ScoreMatrix& x, const ScoreMatrix& y, Rng& rng) {
  const auto stat = [](const std::vector<ScoreMatrix>& s) { return probability_of_improvement(s[0], s[1]); };
  return estimate_node(probability_of_improvement(x, y),
                       stratified_bootstrap({&x, &y}, stat, kBootstrapReps, kConfidence, rng));
}

}  // namespace

Node summarise_study(const std::vector<StudyRun>& runs, const std::string& seed_key, std::uint64_t seed) {
  /* configurations in first-seen order */
  std::vector<std::string> names;
  std::vector<std::vector<const StudyRun*>> members;
  for (const StudyRun& r : runs) {
    std::string name;
    for (const auto& [k, v] : r.values)
      if (k == "configuration") name += (name.empty() ? "" : ", ") + v;  // a named configuration (study.configurations)
      else if (k != seed_key) name += (name.empty() ? "" : ", ") + k + "=" + v;
    if (name.empty()) name = "all";
    std::size_t i = 0;
    while (i < names.size() && names[i] != name) ++i;
    if (i == names.size()) names.push_back(name), members.emplace_back();
    members[i].push_back(&r);
  }
  Node out = Node::make_map({}, "");
  out.set("seed_key", string_node(seed_key));
  Node configs = Node::make_sequence({}, "");
  for (std::size_t i = 0; i < names.size(); ++i) {
    Node c = Node::make_map({}, "");
    c.set("name", string_node(names[i]));
    Node values = Node::make_map({}, ""), seeds = Node::make_sequence({}, ""), run_names = Node::make_sequence({}, "");
    for (const auto& [k, v] : members[i].front()->values)
      if (k != seed_key) values.set(k, string_node(v));
    for (const StudyRun* r : members[i]) {
      for (const auto& [k, v] : r->values)
        if (k == seed_key) seeds.push_back(string_node(v));
      run_names.push_back(string_node(r->name));
    }
    c.set("values", values);
    c.set("seeds", seeds);
    c.set("runs", run_names);
    Node conds = Node::make_map({}, "");
    for (const char* cond : kConditions) {
      Node e = Node::make_map({}, "");
      double falls = 0, rollouts = 0;
      Node per_seed = Node::make_sequence({}, "");
      std::vector<double> speed, cadence;
      bool any = false;
      for (const StudyRun* r : members[i]) {
        const double k = number_at(&r->metrics, std::string("falls.") + cond + ".falls");
        const double n = number_at(&r->metrics, std::string("falls.") + cond + ".rollouts");
        if (std::isfinite(n)) any = true, falls += k, rollouts += n;
        per_seed.push_back(number_node(k));
        speed.push_back(number_at(&r->metrics, std::string("gait.") + cond + ".walking_speed.mean"));
        cadence.push_back(number_at(&r->metrics, std::string("gait.") + cond + ".cadence.mean"));
      }
      if (!any) continue;
      e.set("falls", number_node(falls));
      e.set("rollouts", number_node(rollouts));
      e.set("falls_per_seed", per_seed);
      e.set("walking_speed", stat_node(speed));
      e.set("cadence", stat_node(cadence));
      for (const char* a : kStudyAlignments) {
        Node al = Node::make_map({}, "");
        for (const char* m : kTable1Metrics) {
          std::vector<double> v;
          for (const StudyRun* r : members[i])
            v.push_back(number_at(&r->metrics, std::string("comparison.") + a + "." + cond + "." + m + ".mean"));
          Node st = stat_node(v);
          const std::string path = std::string("comparison.") + a + "." + cond + "." + m;
          Rng rng(derive_seed(seed, "iqm/" + names[i] + "/" + path));
          st.set("iqm", iqm_node(scores_of(members[i], path), rng));
          al.set(m, st);
        }
        e.set(a, al);
      }
      conds.set(cond, e);
    }
    c.set("conditions", conds);
    /* every seed's own row: its falls and its mean over rollouts (corrected) */
    Node per_run = Node::make_sequence({}, "");
    for (const StudyRun* r : members[i]) {
      Node row = Node::make_map({}, "");
      row.set("run", string_node(r->name));
      for (const auto& [k, v] : r->values)
        if (k == seed_key) row.set("seed", string_node(v));
      row.set("falls", number_node(number_at(&r->metrics, "falls.corrected.falls")));
      row.set("rollouts", number_node(number_at(&r->metrics, "falls.corrected.rollouts")));
      for (const char* a : kStudyAlignments) {
        Node al = Node::make_map({}, "");
        for (const char* m : kTable1Metrics)
          al.set(m, number_node(number_at(&r->metrics, std::string("comparison.") + a + ".corrected." + m + ".mean")));
        row.set(a, al);
      }
      per_run.push_back(row);
    }
    c.set("per_run", per_run);
    /* P(corrected better than pathological), over seeds × rollouts */
    Node improvement = Node::make_map({}, "");
    for (const char* a : kStudyAlignments) {
      Node al = Node::make_map({}, "");
      for (const char* m : kTable1Metrics) {
        const std::string at = std::string("comparison.") + a + ".";
        Rng rng(derive_seed(seed, "improvement/" + names[i] + "/" + a + "/" + m));
        al.set(m, improvement_node(scores_of(members[i], at + "corrected." + m),
                                   scores_of(members[i], at + "pathological." + m), rng));
      }
      improvement.set(a, al);
    }
    c.set("improvement_over_pathological", improvement);
    configs.push_back(c);
  }
  out.set("configurations", configs);
  /* every pair of configurations: P(the first's corrected gait better than the second's) */
  Node pairs = Node::make_sequence({}, "");
  for (std::size_t i = 0; i < names.size(); ++i)
    for (std::size_t j = i + 1; j < names.size(); ++j) {
      Node pr = Node::make_map({}, "");
      pr.set("first", string_node(names[i]));
      pr.set("second", string_node(names[j]));
      for (const char* a : kStudyAlignments) {
        Node al = Node::make_map({}, "");
        for (const char* m : kTable1Metrics) {
          const std::string path = std::string("comparison.") + a + ".corrected." + m;
          Rng rng(derive_seed(seed, "pair/" + names[i] + "/" + names[j] + "/" + a + "/" + m));
          al.set(m, improvement_node(scores_of(members[i], path), scores_of(members[j], path), rng));
        }
        pr.set(a, al);
      }
      pairs.push_back(pr);
    }
  out.set("comparisons", pairs);
  Node method = Node::make_map({}, "");
  method.set("bootstrap_reps", number_node(kBootstrapReps));
  method.set("confidence", number_node(kConfidence));
  method.set("seed", string_node(std::to_string(seed)));
  out.set("statistics", method);
  return out;
}

namespace {

/* "0.82 [0.61, 0.97]" of an {value, ci} node */
std::string estimate_text(const Node* e, const char* f = "%.4g") {
  if (e == nullptr) return "n/a";
  const Node* ci = e->find("ci");
  std::string t = fmt(number_at(e, "value"), f);
  if (ci && ci->is_sequence() && ci->items().size() == 2)
    t += " [" + fmt(ci->items()[0].is_number() ? ci->items()[0].as_double() : NAN, f) + ", " +
         fmt(ci->items()[1].is_number() ? ci->items()[1].as_double() : NAN, f) + "]";
  return t;
}

std::vector<Table> study_tables(const Node& summary, std::vector<std::string>& titles) {
  std::vector<Table> tables;
  const Node* configs = summary.find("configurations");
  if (!configs || !configs->is_sequence()) return tables;
  const PaperTable1 paper;
  for (const Node& c : configs->items()) {
    const std::string name = c.get_string("name", "");
    const Node* conds = c.find("conditions");
    const double n_runs = c.find("runs") ? static_cast<double>(c.at("runs").items().size()) : 0;
    const bool seeded = c.find("seeds") && !c.at("seeds").items().empty();
    const std::string over = "mean ± SD over " + fmt(n_runs, "%.0f") + (seeded ? " training seeds" : " runs");
    /* Table 1 (time alignment, the paper's) with falls, speed and cadence */
    Table t;
    t.header = {"condition", "falls", "MSE (ours)", "MSE (paper)", "MAE (ours)", "MAE (paper)",
                "dissimilarity (ours)", "dissimilarity (paper)", "speed [m/s]", "cadence [steps/min]"};
    for (const char* cond : kConditions) {
      const Node* e = conds ? conds->find(cond) : nullptr;
      if (!e) continue;
      std::vector<std::string> row{cond, fmt(number_at(e, "falls"), "%.0f") + "/" + fmt(number_at(e, "rollouts"), "%.0f")};
      for (std::size_t m = 0; m < 3; ++m) {
        row.push_back(format_summary(summary_of(e->find_path(std::string("time.") + kTable1Metrics[m]))));
        const std::string c_name = cond;
        row.push_back(c_name == "pathological" ? format_summary(paper.pathological[m])
                      : c_name == "corrected"  ? format_summary(paper.corrected[m])
                                               : "");
      }
      row.push_back(format_summary(summary_of(e->find("walking_speed"))));
      row.push_back(format_summary(summary_of(e->find("cadence"))));
      t.rows.push_back(row);
    }
    titles.push_back(name + ": Table 1 (time alignment), " + over);
    tables.push_back(t);
    /* every alignment */
    Table a;
    a.header = {"alignment", "condition", "MSE [rad²]", "MAE [rad]", "dissimilarity"};
    for (const char* al : kStudyAlignments)
      for (const char* cond : {"pathological", "corrected"}) {
        const Node* e = conds ? conds->find(cond) : nullptr;
        if (!e) continue;
        std::vector<std::string> row{al, cond};
        for (const char* m : kTable1Metrics)
          row.push_back(format_summary(summary_of(e->find_path(std::string(al) + "." + m))));
        a.rows.push_back(row);
      }
    titles.push_back(name + ": every alignment (" + over + ")");
    tables.push_back(a);
    /* the robust view: IQM over seeds × rollouts and the probability of improvement, with their intervals */
    Table r;
    r.header = {"alignment", "metric", "corrected: mean ± SD over seeds", "corrected: IQM [95 % CI]",
                "pathological: IQM", "P(corrected < pathological) [95 % CI]"};
    for (const char* al : kStudyAlignments)
      for (const char* m : kTable1Metrics) {
        const Node* cor = conds ? conds->find_path(std::string("corrected.") + al + "." + m) : nullptr;
        const Node* pat = conds ? conds->find_path(std::string("pathological.") + al + "." + m) : nullptr;
        const Node* imp = c.find_path(std::string("improvement_over_pathological.") + al + "." + m);
        if (cor == nullptr) continue;
        r.rows.push_back({al, m, format_summary(summary_of(cor)), estimate_text(cor->find("iqm")),
                          fmt(number_at(pat, "iqm.value")), estimate_text(imp, "%.2f")});
      }
    titles.push_back(name + ": interquartile mean and probability of improvement over seeds × rollouts");
    tables.push_back(r);
    /* every seed's own row */
    Table p;
    p.header = {"run", "seed", "falls", "time MSE", "time MAE", "time dissimilarity", "gait-cycle MSE",
                "gait-cycle MAE", "gait-cycle dissimilarity"};
    if (const Node* runs = c.find("per_run"); runs && runs->is_sequence())
      for (const Node& row : runs->items()) {
        std::vector<std::string> cells{row.get_string("run", ""), row.get_string("seed", ""),
                                       fmt(number_at(&row, "falls"), "%.0f") + "/" +
                                           fmt(number_at(&row, "rollouts"), "%.0f")};
        for (const char* al : {"time", "gait_cycle"})
          for (const char* m : kTable1Metrics) cells.push_back(fmt(number_at(&row, std::string(al) + "." + m)));
        p.rows.push_back(cells);
      }
    titles.push_back(name + ": every training seed (corrected; mean over its rollouts; falls of its rollouts)");
    tables.push_back(p);
  }
  /* configurations against each other */
  if (const Node* pairs = summary.find("comparisons"); pairs && pairs->is_sequence() && !pairs->items().empty()) {
    Table q;
    q.header = {"first", "second", "alignment", "P(first < second): MSE", "MAE", "dissimilarity"};
    for (const Node& pr : pairs->items())
      for (const char* al : kStudyAlignments) {
        std::vector<std::string> row{pr.get_string("first", ""), pr.get_string("second", ""), al};
        for (const char* m : kTable1Metrics) row.push_back(estimate_text(pr.find_path(std::string(al) + "." + m), "%.2f"));
        q.rows.push_back(row);
      }
    titles.push_back("configurations compared: the probability that the first's corrected gait scores lower (better) "
                     "than the second's, over seeds × rollouts [95 % CI]");
    tables.push_back(q);
  }
  return tables;
}

const char* kStudyNote =
    "Each training seed's value is its mean over the evaluation rollouts (the same evaluation seeds for every "
    "training seed and condition; healthy and pathological rollouts do not depend on the policy, so their SD over "
    "training seeds is 0). Falls are summed over seeds. Nothing was selected on these seeds. The interquartile mean "
    "(IQM) is the mean of the middle half of every rollout score of every seed; its interval and every probability "
    "of improvement's are 95 % percentile intervals of a stratified bootstrap (each evaluation rollout's seeds "
    "redrawn, 2000 resamples; Agarwal et al. 2021). With 3-5 training seeds these intervals are wide: they say how "
    "little a handful of seeds can settle, and a probability near 0.5 is no evidence either way.";

}  // namespace

std::string render_study_markdown(const Node& summary, const std::string& title) {
  std::vector<std::string> titles;
  const std::vector<Table> tables = study_tables(summary, titles);
  std::string m = "# " + title + "\n\n" + kStudyNote + " " + kFallTreatment + " " + kCadenceNote + "\n";
  for (std::size_t i = 0; i < tables.size(); ++i) m += "\n## " + titles[i] + "\n\n" + md_table(tables[i]);
  return m + limitations_markdown(study_limitation_items(summary), "");
}

std::string render_study_html(const Node& summary, const std::string& title) {
  std::vector<std::string> titles;
  const std::vector<Table> tables = study_tables(summary, titles);
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" + html_escape(title) +
                  "</title>\n<style>body{font-family:sans-serif;max-width:1200px;margin:2em auto;padding:0 1em}"
                  "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:4px 8px;"
                  "text-align:right}th{background:#eee}td:first-child,th:first-child{text-align:left}</style>"
                  "</head><body>\n<h1>" +
                  html_escape(title) + "</h1>\n<p>" + html_escape(kStudyNote) + " " + html_escape(kFallTreatment) +
                  " " + html_escape(kCadenceNote) + "</p>\n";
  for (std::size_t i = 0; i < tables.size(); ++i) h += "<h2>" + html_escape(titles[i]) + "</h2>\n" + html_table(tables[i]);
  return h + limitations_html(study_limitation_items(summary), "") + "</body></html>\n";
}

}  // namespace exo::report
