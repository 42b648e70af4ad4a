#include "report/text.h"

#include <cmath>
#include <cstdio>

namespace exo::report {

double number_at(const Node* n, const std::string& path) {
  const Node* v = n ? n->find_path(path) : nullptr;
  return v && v->is_number() ? v->as_double() : NAN;
}

Summary summary_at(const Node* condition, const std::string& metric) {
  Summary s;
  s.mean = number_at(condition, metric + ".mean");
  s.sd = number_at(condition, metric + ".sd");
  const double n = number_at(condition, metric + ".n");
  s.n = std::isfinite(n) ? static_cast<int>(n) : 0;
  return s;
}

std::string alignment_of(const Node& metrics) {
  const Node* a = metrics.find("table_alignment");
  return a && a->is_scalar() ? a->text() : "time";
}

std::string fmt(double v, const char* f) {
  if (!std::isfinite(v)) return "n/a";
  char buf[48];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}


std::string html_table(const Table& t) {
  std::string s = "<table>\n<tr>";
  for (const auto& h : t.header) s += "<th>" + html_escape(h) + "</th>";
  s += "</tr>\n";
  for (const auto& r : t.rows) {
    s += "<tr>";
    for (const auto& c : r) s += "<td>" + html_escape(c) + "</td>";
    s += "</tr>\n";
  }
  return s + "</table>\n";
}

std::string md_table(const Table& t) {
  const auto cell = [](std::string c) {
    for (std::size_t p = 0; (p = c.find('|', p)) != std::string::npos; p += 2) c.replace(p, 1, "\\|");
    return c;
  };
  std::string s = "|";
  for (const auto& h : t.header) s += " " + cell(h) + " |";
  s += "\n|";
  for (std::size_t i = 0; i < t.header.size(); ++i) s += "---|";
  s += "\n";
  for (const auto& r : t.rows) {
    s += "|";
    for (const auto& c : r) s += " " + cell(c) + " |";
    s += "\n";
  }
  return s;
}

const char* const kFallTreatment =
    "Falls count: every rollout is compared over the same window; one that fell has its fallen state held to the "
    "window's end (under gait-cycle alignment those rows are compared with the healthy mean cycle), so no rollout "
    "is left out and a fall scores worse than walking on.";

const char* const kCadenceNote =
    "Time alignment, the paper's, pairs samples taken at the same time since the start: a gait at another cadence "
    "drifts out of phase with the healthy one within a few strides, so it loses under time alignment even where its "
    "strides match the healthy ones; the gait-cycle and DTW rows below compare the strides themselves.";

}  // namespace exo::report
