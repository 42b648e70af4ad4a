// The reward-weight sweep in the run report: sweep.json's shape checked, its ranking and term splits, its section
// as HTML and Markdown, and its tree for report.h5.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string_view>

#include "report/report.h"
#include "report/text.h"

namespace exo::report {

namespace {

/* ---- the reward-weight sweep (exo-sweep's sweep.json) ---- */

/* a value sweep.json may write as null where it is not finite */
void expect_number_or_null(const Node& n) {
  if (!n.is_null() && !n.is_number()) n.fail("expected a number or null, got " + n.describe());
}

void expect_string(const Node& n) {
  if (!n.is_scalar() || !n.quoted()) n.fail("expected a string, got " + n.describe());
}

const Node& expect_map(const Node& parent, const char* key) {
  const Node& n = parent.at(key);
  if (!n.is_map()) n.fail("expected a map, got " + n.describe());
  return n;
}

std::int64_t expect_integer(const Node& parent, const char* key, std::int64_t min) {
  const Node& n = parent.at(key);
  const std::int64_t v = n.as_int();
  if (v < min) n.fail("expected an integer >= " + std::to_string(min) + ", got " + n.describe());
  return v;
}

void check_weights(const Node& parent) {
  const Node& w = expect_map(parent, "weights");
  for (const char* t : kSweepTerms) w.at(t).as_double();
}

/* {mean, sd} (and n where `with_n`), each a number or null */
void check_statistic(const Node& parent, const char* key, bool with_n) {
  const Node& s = expect_map(parent, key);
  expect_number_or_null(s.at("mean"));
  expect_number_or_null(s.at("sd"));
  if (with_n) expect_integer(s, "n", 0);
}

/* the points in rank order, best first (check_sweep made the ranks unique) */
std::vector<const Node*> ranked_points(const Node& sweep) {
  std::vector<const Node*> points;
  for (const Node& p : sweep.at("points").items()) points.push_back(&p);
  std::sort(points.begin(), points.end(),
            [](const Node* a, const Node* b) { return a->at("rank").as_int() < b->at("rank").as_int(); });
  return points;
}

const Node* point_labelled(const Node& sweep, const std::string& label) {
  for (const Node& p : sweep.at("points").items())
    if (p.at("label").text() == label) return &p;
  return nullptr;
}

/* "w_v = 10, w_grf = −3, w_limit = 0, w_disc = 10" */
std::string weights_text(const Node& weights) {
  const char* names[] = {"w_v", "w_grf", "w_limit", "w_disc"};
  std::string s;
  for (std::size_t t = 0; t < kSweepTerms.size(); ++t)
    s += (t ? ", " : "") + std::string(names[t]) + " = " + fmt(weights.at(kSweepTerms[t]).as_double());
  return s;
}

const char* term_name(const std::string& term) {
  if (term == "velocity") return "velocity (w_v)";
  if (term == "grf") return "GRF (w_grf)";
  if (term == "limit") return "joint-limit (w_limit)";
  return "discriminator (w_disc)";
}

std::string points_text(int n) { return std::to_string(n) + (n == 1 ? " point" : " points"); }

std::string split_text(const TermSplit& s) {
  if (!std::isfinite(s.change())) {
    return std::string(term_name(s.term)) + ": not separable (" +
           (s.n_on ? "on" : "off") + " at every point with a result)";
  }
  return std::string(term_name(s.term)) + ": on " + fmt(s.mean_on) + " over " + points_text(s.n_on) + " vs off " +
         fmt(s.mean_off) + " over " + points_text(s.n_off) + ", change " + fmt(s.change(), "%+.3g");
}

/* the answer to "does the discriminator term matter most?", from the on/off splits */
std::string matters_most(const Node& sweep) {
  const std::vector<TermSplit> splits = sweep_term_splits(sweep);
  const int best = dominant_term(splits);
  std::string s = "Does the discriminator term matter most? ";
  if (best < 0) {
    s += "This grid cannot tell: no term's weight is zero at some points and non-zero at others.";
  } else {
    const TermSplit& disc = splits[kSweepTerms.size() - 1];
    const TermSplit& top = splits[static_cast<std::size_t>(best)];
    if (top.term == "disc") {
      s += "Yes: ";
    } else if (!std::isfinite(disc.change())) {
      s += "This grid cannot tell for the discriminator term, whose weight is never switched; ";
    } else {
      s += "No: ";
    }
    s += "splitting the points by whether a term's weight is non-zero, the mean validation dissimilarity changes "
         "most for the " + std::string(term_name(top.term)) + " term (on " + fmt(top.mean_on) + " over " +
         points_text(top.n_on) + " vs off " + fmt(top.mean_off) + " over " + points_text(top.n_off) + ", change " +
         fmt(top.change(), "%+.3g") + ").";
    std::string others;
    for (const TermSplit& t : splits)
      if (&t != &top) others += (others.empty() ? "" : "; ") + split_text(t);
    s += " Other terms: " + others + ". These are averages over the grid, not one-term changes with the rest held.";
  }
  return s;
}

/* every point in rank order and the pathological reference; `text` makes a cell from file text (labels) */
Table sweep_table(const Node& sweep, std::string (*text)(const std::string&)) {
  Table t;
  t.header = {"rank", "point", "w_v", "w_grf", "w_limit", "w_disc", "dissimilarity", "MSE", "MAE", "falls",
              "speed [m/s]"};
  const std::string selected = sweep.at("selected").at("label").text();
  const Node& paper = sweep.at("paper").at("label");
  for (const Node* p : ranked_points(sweep)) {
    const std::string label = p->at("label").text();
    std::string point = text(label);
    if (label == selected) point += " (selected)";
    if (!paper.is_null() && label == paper.text()) point += " (paper's weights)";
    std::vector<std::string> row{std::to_string(p->at("rank").as_int()), point};
    for (const char* w : kSweepTerms) row.push_back(fmt(p->at("weights").at(w).as_double()));
    for (const char* m : {"dissimilarity", "mse", "mae"}) row.push_back(format_summary(summary_at(p, m)));
    const Node& falls = p->at("falls");
    row.push_back(std::to_string(falls.at("total").as_int()) + "/" + std::to_string(falls.at("rollouts").as_int()));
    row.push_back(format_summary(summary_at(p, "speed")));
    t.rows.push_back(row);
  }
  const Node& ref = sweep.at("reference").at("pathological");
  std::vector<std::string> row{"—", "pathological (no exoskeleton)", "—", "—", "—", "—"};
  for (const char* m : {"dissimilarity", "mse", "mae"}) row.push_back(format_summary(summary_at(&ref, m)));
  row.push_back(std::to_string(ref.at("falls").as_int()) + "/" + std::to_string(ref.at("rollouts").as_int()));
  row.push_back(fmt(number_at(&ref, "speed")));
  t.rows.push_back(row);
  return t;
}

/* the section's text around its table (plain text; each renderer escapes it) */
struct SweepText {
  std::vector<std::string> before;  ///< paragraphs before the table (all of them when the sweep is disabled).
  std::vector<std::string> after;
  bool table = false;
};

SweepText sweep_text(const Node& sweep) {
  SweepText out;
  if (!sweep.at("enabled").as_bool()) {
    out.before.push_back("No reward-weight sweep was run: " + sweep.at("reason").text());
    return out;
  }
  out.table = true;
  const std::size_t n = sweep.at("points").size();
  std::string seeds;
  for (const Node& s : sweep.at("seeds").items()) seeds += (seeds.empty() ? "" : ", ") + s.text();
  const Node& v = sweep.at("validation");
  out.before.push_back(
      "A policy was trained at each of " + std::to_string(n) +
      " points of reward weights of r = w_v r_v + w_grf r_grf + w_limit r_limit + w_disc r_disc, for " +
      std::to_string(sweep.at("total_steps").as_int()) + " environment steps per training seed (" +
      (sweep.at("seeds").size() == 1 ? "training seed " : "training seeds ") + seeds + "), and evaluated on " +
      std::to_string(v.at("episodes").as_int()) + " validation episodes of " + fmt(v.at("duration").as_double()) +
      " s each (corrected vs healthy, " + sweep.at("alignment").text() +
      " alignment); validation seeds are drawn apart from the evaluation stage's reported seeds. Values are mean "
      "± SD over training seeds of each seed's mean over its validation episodes; falls are summed over seeds.");
  out.before.push_back("Selection: " + sweep.at("selection").text() + ".");
  const std::string selected = sweep.at("selected").at("label").text();
  const Node* sel = point_labelled(sweep, selected);
  const std::string of = " of " + std::to_string(n);
  std::string line = "Selected: " + selected + " (rank " + std::to_string(sel->at("rank").as_int()) + of + "), " +
                     weights_text(sweep.at("selected").at("weights")) + ". The paper's weights: " +
                     weights_text(sweep.at("paper").at("weights"));
  const Node& paper = sweep.at("paper").at("label");
  if (paper.is_null()) {
    line += ", not a point of this grid.";
  } else {
    const std::int64_t rank = point_labelled(sweep, paper.text())->at("rank").as_int();
    line += ", point " + paper.text() + " (rank " + std::to_string(rank) + of + ").";
  }
  out.after.push_back(line);
  out.after.push_back(matters_most(sweep));
  /* the report's bytes must not depend on wall time or on how often the sweep was interrupted: the job count and
     the ranks only (what ran and what was reused, and how long it took, stay in sweep.json's `timing`) */
  if (const Node* timing = sweep.find("timing"); timing && timing->is_map()) {
    const double jobs = number_at(timing, "jobs_run") + number_at(timing, "jobs_reused");
    out.after.push_back("The sweep trained " + fmt(jobs, "%.0f") + " jobs (points × training seeds) on " +
                        fmt(number_at(timing, "ranks"), "%.0f") + (number_at(timing, "ranks") == 1 ? " rank" : " ranks") +
                        "; its wall time and how many jobs a rerun reused are in sweep.json (`timing`).");
  }
  return out;
}

std::string as_is(const std::string& s) { return s; }

/* file text as a Markdown table cell: markdown_escape's, less its escape of '|', which md_table adds itself */
std::string markdown_cell(const std::string& s) {
  std::string c = markdown_escape(s);
  for (std::size_t p = 0; (p = c.find("\\|", p)) != std::string::npos; ++p) c.erase(p, 1);
  return c;
}

/* a sequence item's key in report.h5: its label, its seed, else its index; no '/' (that would nest groups) */
std::string item_key(const Node& item, std::size_t index) {
  std::string key = std::to_string(index);
  if (const Node* l = item.is_map() ? item.find("label") : nullptr; l && l->is_scalar()) {
    key = l->text();
  } else if (const Node* s = item.is_map() ? item.find("seed") : nullptr; s && s->is_scalar()) {
    key = "seed_" + s->text();
  }
  std::replace(key.begin(), key.end(), '/', '_');
  return key;
}

}  // namespace

std::string sweep_html(const Node& sweep) {
  const SweepText t = sweep_text(sweep);
  std::string h = "<h2>Reward-weight sweep</h2>\n";
  for (const std::string& p : t.before) h += "<p>" + html_escape(p) + "</p>\n";
  if (t.table) h += html_table(sweep_table(sweep, as_is));  // html_table escapes every cell
  for (const std::string& p : t.after) h += "<p>" + html_escape(p) + "</p>\n";
  return h;
}

std::string sweep_markdown(const Node& sweep) {
  const SweepText t = sweep_text(sweep);
  std::string m = "\n## Reward-weight sweep\n\n";
  for (const std::string& p : t.before) m += markdown_escape(p) + "\n\n";
  if (t.table) m += md_table(sweep_table(sweep, markdown_cell)) + "\n";
  for (const std::string& p : t.after) m += markdown_escape(p) + "\n\n";
  return m;
}


void check_sweep(const Node& sweep) {
  if (!sweep.is_map()) sweep.fail("expected exo-sweep's sweep (a map), got " + sweep.describe());
  if (!sweep.at("enabled").as_bool()) {
    check_keys(sweep, {"enabled", "reason"});
    expect_string(sweep.at("reason"));
    return;
  }
  for (const char* k : {"alignment", "selection"}) expect_string(sweep.at(k));
  expect_integer(sweep, "total_steps", 1);
  const Node& seeds = sweep.at("seeds");
  if (!seeds.is_sequence() || seeds.size() == 0)
    seeds.fail("expected a non-empty sequence of seeds, got " + seeds.describe());
  for (const Node& s : seeds.items()) s.as_int();
  const Node& validation = expect_map(sweep, "validation");
  expect_integer(validation, "episodes", 1);
  validation.at("duration").as_double();
  const Node& ref = expect_map(expect_map(sweep, "reference"), "pathological");
  for (const char* m : {"dissimilarity", "mse", "mae"}) check_statistic(ref, m, false);
  expect_integer(ref, "falls", 0);
  expect_integer(ref, "rollouts", 0);
  expect_number_or_null(ref.at("speed"));
  const Node& points = sweep.at("points");
  if (!points.is_sequence() || points.size() == 0)
    points.fail("expected a non-empty sequence of points, got " + points.describe());
  std::vector<std::string> labels;
  std::vector<bool> rank_seen(points.size(), false);
  for (const Node& p : points.items()) {
    if (!p.is_map()) p.fail("expected a map (a point), got " + p.describe());
    const Node& label = p.at("label");
    expect_string(label);
    if (std::find(labels.begin(), labels.end(), label.text()) != labels.end())
      label.fail("duplicate point label " + label.describe());
    labels.push_back(label.text());
    check_weights(p);
    const Node& rank = p.at("rank");
    const std::int64_t r = rank.as_int();
    if (r < 1 || r > static_cast<std::int64_t>(points.size()) || rank_seen[static_cast<std::size_t>(r - 1)])
      rank.fail("expected a rank in 1.." + std::to_string(points.size()) + " that no other point has, got " +
                rank.describe());
    rank_seen[static_cast<std::size_t>(r - 1)] = true;
    for (const char* m : {"dissimilarity", "mse", "mae", "speed"}) check_statistic(p, m, true);
    const Node& falls = expect_map(p, "falls");
    expect_integer(falls, "total", 0);
    expect_integer(falls, "rollouts", 0);
    const Node& per_seed = p.at("seeds");
    if (!per_seed.is_sequence()) per_seed.fail("expected a sequence of per-seed results, got " + per_seed.describe());
    for (const Node& s : per_seed.items()) expect_integer(s, "seed", std::numeric_limits<std::int64_t>::min());
  }
  const Node& selected = expect_map(sweep, "selected");
  const Node& selected_label = selected.at("label");
  expect_string(selected_label);
  if (std::find(labels.begin(), labels.end(), selected_label.text()) == labels.end())
    selected_label.fail("expected the label of a point, got " + selected_label.describe());
  check_weights(selected);
  const Node& paper = expect_map(sweep, "paper");
  check_weights(paper);
  const Node& paper_label = paper.at("label");
  if (!paper_label.is_null()) {
    expect_string(paper_label);
    if (std::find(labels.begin(), labels.end(), paper_label.text()) == labels.end())
      paper_label.fail("expected null or the label of a point, got " + paper_label.describe());
  }
  if (const Node* timing = sweep.find("timing"); timing && !timing->is_map())
    timing->fail("expected a map, got " + timing->describe());
}

std::vector<TermSplit> sweep_term_splits(const Node& sweep) {
  std::vector<TermSplit> splits;
  for (const char* term : kSweepTerms) {
    TermSplit s;
    s.term = term;
    double on = 0, off = 0;
    for (const Node& p : sweep.at("points").items()) {
      const double d = number_at(&p, "dissimilarity.mean");
      if (!std::isfinite(d)) continue;
      if (p.at("weights").at(term).as_double() != 0) {
        on += d, ++s.n_on;
      } else {
        off += d, ++s.n_off;
      }
    }
    s.mean_on = s.n_on ? on / s.n_on : NAN;
    s.mean_off = s.n_off ? off / s.n_off : NAN;
    splits.push_back(s);
  }
  return splits;
}

int dominant_term(const std::vector<TermSplit>& splits) {
  int best = -1;
  for (std::size_t i = 0; i < splits.size(); ++i) {
    const double c = std::fabs(splits[i].change());
    if (!std::isfinite(c)) continue;
    const double top = best < 0 ? -1 : std::fabs(splits[static_cast<std::size_t>(best)].change());
    /* the question is about the discriminator: on a tie it is named, so "yes" is not lost to the order */
    if (c > top || (c == top && splits[i].term == "disc")) best = static_cast<int>(i);
  }
  return best;
}

Node sweep_h5_tree(const Node& n) {
  if (n.is_map()) {
    Node m = Node::make_map({}, "");
    for (const auto& e : n.entries()) m.set(e.key, sweep_h5_tree(e.value));
    return m;
  }
  if (!n.is_sequence()) return n;
  const bool scalars = std::all_of(n.items().begin(), n.items().end(), [](const Node& i) { return i.is_scalar(); });
  if (scalars) {
    std::string joined;
    for (const Node& i : n.items()) joined += (joined.empty() ? "" : ", ") + i.text();
    return string_node(joined);
  }
  Node m = Node::make_map({}, "");
  for (std::size_t i = 0; i < n.items().size(); ++i) m.set(item_key(n.items()[i], i), sweep_h5_tree(n.items()[i]));
  return m;
}

}  // namespace exo::report
