// The reproduction's report as documents: Table 1 beside the paper's values, Table 2 (what the exoskeleton does for
// the patient, and which features carry the MSE), the alternative alignments, gait measures, the reward-weight sweep
// (when the report reads one), figures and a provenance appendix, rendered as self-contained HTML (figures inlined,
// no external references) and as Markdown. Pure functions of their inputs; src/io writes the files.
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "core/node.h"
#include "report/limitations.h"

namespace exo::report {

/// A mean ± SD over rollouts (n finite values); NaN when absent.
struct Summary {
  double mean = 0;
  double sd = 0;
  int n = 0;
};

/// The paper's Table 1 (MSE, MAE, dissimilarity; mean ± SD over 10 rollouts).
struct PaperTable1 {
  std::array<Summary, 3> pathological{{{1.09, 0.012, 10}, {2.12, 0.014, 10}, {14.33, 0.002, 10}}};
  std::array<Summary, 3> corrected{{{0.96, 0.001, 10}, {1.82, 0.001, 10}, {6.89, 0.004, 10}}};
};

/// The three Table 1 columns, in order.
inline constexpr std::array<const char*, 3> kTable1Metrics = {"mse", "mae", "dissimilarity"};

/// One row of Table 1: our values and the paper's.
struct Table1Row {
  std::string condition;         ///< "pathological" or "corrected".
  std::array<Summary, 3> ours;   ///< per kTable1Metrics (NaN mean when the condition is missing).
  std::array<Summary, 3> paper;
};

/// Table 1 from a metrics.json tree (exo-metrics) at its `table_alignment`.
std::vector<Table1Row> make_table1(const Node& metrics, const PaperTable1& paper = {});

/// Relative change from pathological to corrected [%] ((corrected − patho) / patho · 100; NaN if undefined).
double relative_change(double pathological, double corrected);

/// A figure to inline.
struct Figure {
  std::string name;     ///< dataset name in report.h5 ("figure1").
  std::string caption;  ///< one paragraph.
  std::string mime;     ///< "image/png" or "image/svg+xml".
  std::string bytes;    ///< the file's content.
  std::string source;   ///< the file it came from (relative), for the caption.
};

/// Everything a report shows.
struct ReportInputs {
  std::string title = "exorehab: Active Gait Rehabilitation using Inverse Reinforcement Learning — reproduction";
  std::string profile;
  std::string created;        ///< UTC time.
  std::string git_revision;
  std::string config_hash;
  std::string config_yaml;    ///< the resolved config of the report's sections.
  std::uint64_t seed = 0;
  std::vector<std::pair<std::string, std::string>> input_hashes;  ///< (input, SHA-256).
  std::vector<std::pair<std::string, std::string>> stages;        ///< (stage, state) from the run folder's lock.
  std::vector<std::string> stale;  ///< reasons the report is older than its inputs (empty: current).
  Node metrics;                    ///< metrics.json.
  Node sweep;                      ///< exo-sweep's sweep.json; null when the stage reads none (then no section).
  std::vector<Figure> figures;
  RunFacts facts;                  ///< what the Limitations section reads beyond metrics.json.
};

/// Checks that `metrics` has exo-metrics' shape before anything is rendered from it: a map with a
/// `table_alignment` string naming a map under `comparison`, and maps `falls` and `gait`, each condition under them
/// a map; where present, `table2.conditions` and each alignment of `feature_breakdown` are maps of conditions'
/// maps. Throws InputError at the offending node (so the message names the file and key).
void check_metrics(const Node& metrics);
/// Checks that a figure's bytes are what its mime type says: a PNG starts with the PNG signature; an SVG has an <svg>
/// element (figures reach the HTML only base64-encoded). Throws InputError naming `path`, the file they came from.
void check_figure(const Figure& figure, const std::string& path);

/// Checks that `sweep` has exo-sweep's sweep.json shape before anything is rendered from it: a map with a boolean
/// `enabled`; when false, a string `reason` and no other key; when true, strings `alignment` and `selection`, an
/// integer `total_steps` >= 1, a non-empty sequence of integer `seeds`, `validation` {episodes, duration},
/// `reference.pathological` {dissimilarity, mse, mae: {mean, sd}, falls, rollouts, speed}, a non-empty sequence
/// `points` (each: a unique string `label`, `weights` {velocity, grf, limit, disc}, a unique integer `rank` in
/// 1..points, {mean, sd, n} under dissimilarity, mse, mae and speed, `falls` {total, rollouts}, a sequence of
/// per-seed maps `seeds`), `selected` {label naming a point, weights} and `paper` {weights, label: null or a point's
/// label}. Statistics may be null (not finite). Throws InputError at the offending node (file and key).
void check_sweep(const Node& sweep);

/// The keys of a sweep point's weights in the reward's order (r = w_v r_v + w_grf r_grf + w_limit r_limit + w_disc
/// r_disc).
inline constexpr std::array<const char*, 4> kSweepTerms = {"velocity", "grf", "limit", "disc"};

/// One reward term's on/off split of a checked sweep's points: the mean over points of their mean validation
/// dissimilarity, over the points where the term's weight is non-zero ("on") and where it is zero ("off"). Points
/// without a finite dissimilarity are left out of both.
struct TermSplit {
  std::string term;      ///< a kSweepTerms key.
  double mean_on = NAN;  ///< NaN when no point has the term on.
  int n_on = 0;
  double mean_off = NAN;  ///< NaN when no point has the term off.
  int n_off = 0;
  /// mean_on − mean_off: how switching the term on moves the mean (NaN unless both sides have points).
  double change() const { return mean_on - mean_off; }
};

/// The split of every term, in kSweepTerms order, of a sweep checked by check_sweep (enabled).
std::vector<TermSplit> sweep_term_splits(const Node& sweep);

/// The index in `splits` of the term whose split changes the mean dissimilarity most (largest |change()|; the
/// discriminator's on a tie, then the earlier term), or -1 when no term has points both on and off.
int dominant_term(const std::vector<TermSplit>& splits);

/// A checked sweep tree for io::write_metric_tree, which stores maps and scalars: sequences of maps become maps keyed
/// by each item's `label` (points) or "seed_<seed>" (per-seed results), sequences of scalars one comma-separated
/// string ("1, 2, 3").
Node sweep_h5_tree(const Node& sweep);

/// Where render_html leaves room for a stale banner added later (exo-pipeline marks a report whose inputs
/// changed after it was built).
inline constexpr const char* kStaleMarker = "<!--exo:stale-->";

/// The self-contained HTML page (UTF-8; figures as data: URIs; no external resource of any kind but the links of the
/// Limitations section to the repository's documents, relative to the report's folder).
std::string render_html(const ReportInputs& in);
/// The Markdown report (figures referenced by file name, next to report.md).
std::string render_markdown(const ReportInputs& in);

/// "1.09 ± 0.012"; "n/a" for NaN.
std::string format_summary(const Summary& s);

/// The caption of a figure the render stage writes, by its file name (figure1*, figure2*, training*, sweep*; else the
/// name).
std::string figure_caption(const std::string& file_name);
/// HTML-escapes text (&, <, >, ", ').
std::string html_escape(const std::string& s);
/// Text as literal Markdown inline text: HTML-escaped (no raw tags), line breaks become spaces (no injected
/// headings, lists or quotes), and Markdown's punctuation backslash-escaped (no emphasis, links or images).
std::string markdown_escape(const std::string& s);
/// A fenced code block holding `text` verbatim: the fence is longer than any run of backticks in it.
std::string markdown_code_block(const std::string& text, const std::string& info = "");

}  // namespace exo::report
