// The report's text building blocks, shared by the run report (report.cpp), Table 2 (table2.cpp), the sweep section
// (sweep_section.cpp) and the study summary (study.cpp): numbers read from metric trees, number formatting, tables
// rendered as HTML and Markdown, and the notes every table carries. Internal to src/report.
#pragma once

#include <string>
#include <vector>

#include "core/node.h"
#include "report/report.h"

namespace exo::report {

/// The number at `path` under `n` (a dotted path), NaN when absent or not a number.
double number_at(const Node* n, const std::string& path);
/// {mean, sd, n} of `metric` under a condition's map; NaN mean when absent.
Summary summary_at(const Node* condition, const std::string& metric);
/// Table 1's alignment: metrics.json's `table_alignment` ("time" when absent).
std::string alignment_of(const Node& metrics);
/// `v` with printf format `f`; "n/a" when not finite.
std::string fmt(double v, const char* f = "%.4g");

/// Rows of a table as cells: used by both renderers.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

/// The table as HTML (every cell escaped) and as Markdown (cells taken as written, '|' escaped).
std::string html_table(const Table& t);
std::string md_table(const Table& t);

/// How falls are scored (every table that counts them says so).
extern const char* const kFallTreatment;
/// Why time alignment penalises a change of cadence.
extern const char* const kCadenceNote;

/// Table 2 and the per-feature breakdown at `alignment` (table2.cpp); empty when `metrics` has no `table2`.
std::string table2_html(const Node& metrics, const std::string& alignment);
std::string table2_markdown(const Node& metrics, const std::string& alignment);

/// The sentence under Table 1 on whether the corrected gait beats the pd_tracking baseline on Table 1's MSE and
/// dissimilarity (baseline.cpp); empty when metrics.json has no pd_tracking at Table 1's alignment.
std::string baseline_verdict(const Node& metrics);

/// The Robustness section (robustness.cpp) from metrics.json's `robustness` (the robustness stage's tree, added by
/// the report stage); empty without it.
std::string robustness_html(const Node& metrics);
std::string robustness_markdown(const Node& metrics);

/// The sweep's section of the run report (sweep_section.cpp), for a sweep checked by check_sweep.
std::string sweep_html(const Node& sweep);
std::string sweep_markdown(const Node& sweep);

}  // namespace exo::report
