#include "core/conditions.h"
#include "render/plots.h"


#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>

#include "core/error.h"
#include "io/atomic_file.h"

namespace exo::render {
namespace {

/* Shortest round-trip decimal text, locale-independent; NaN and infinities as gnuplot's missing
 * "NaN". */
std::string num(double v) {
  if (!std::isfinite(v)) return "NaN";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

/* The terminal lines for one output: pngcairo or svg, white background, no enhanced-text markup. */
std::string terminal(bool png, const FigureOptions& o, const std::string& out) {
  std::string s = png ? "set terminal pngcairo" : "set terminal svg";
  s += " size " + std::to_string(o.width) + "," + std::to_string(o.height) + " noenhanced font " +
       gnuplot_quote(o.font) + " background '#ffffff'\n";
  return s + "set output " + gnuplot_quote(out) + "\n";
}

/* Emits `body` once per requested terminal, closing each output before the next. */
std::string for_each_terminal(const std::string& head, const std::string& body,
                              const FigureOptions& o, const std::string& png_out,
                              const std::string& svg_out) {
  std::string s = head;
  for (int t = 0; t < 2; ++t) {
    const std::string& out = t == 0 ? png_out : svg_out;
    if (out.empty()) continue;
    s += terminal(t == 0, o, out) + body + "unset multiplot\nset output\n";
  }
  return s;
}

std::string multiplot_line(int panels, const FigureOptions& o) {
  const int cols = std::max(1, std::min(o.columns, panels));
  const int rows = (panels + cols - 1) / cols;
  std::string s = "set multiplot layout " + std::to_string(rows) + "," + std::to_string(cols);
  if (!o.title.empty()) s += " title " + gnuplot_quote(o.title) + " font ',14'";
  return s + "\n";
}

void check_options(const FigureOptions& o, const char* where) {
  if (o.png_path.empty() && o.svg_path.empty())
    throw InputError(where, "expected a PNG or SVG path, got neither");
  if (o.width < 16 || o.height < 16 || o.width > 20000 || o.height > 20000) {
    throw InputError(where, "expected a size of 16..20000 px, got " + std::to_string(o.width) +
                                "x" + std::to_string(o.height));
  }
}

/* Runs the script on temp paths and publishes both outputs only when gnuplot succeeded. */
template <class MakeScript>
std::string write_figure(const FigureOptions& o, MakeScript make_script) {
  for (const std::string* p : {&o.png_path, &o.svg_path}) {
    const std::filesystem::path parent = std::filesystem::path(*p).parent_path();
    if (!p->empty() && !parent.empty()) io::make_dirs(parent.string());
  }
  std::optional<io::TempFile> png, svg;
  if (!o.png_path.empty()) png.emplace(o.png_path);
  if (!o.svg_path.empty()) svg.emplace(o.svg_path);
  /* gnuplot's message file goes beside the figure, in the stage's folder, where the runner cleans up after a kill */
  const std::filesystem::path first = std::filesystem::path(o.png_path.empty() ? o.svg_path : o.png_path);
  std::string warnings =
      run_gnuplot(make_script(png ? png->temp() : std::string(), svg ? svg->temp() : std::string()),
                  first.has_parent_path() ? first.parent_path().string() : std::string("."), o.gnuplot);
  for (std::optional<io::TempFile>* t : {&png, &svg}) {
    if (!*t) continue;
    if (!io::file_exists((*t)->temp())) throw InputError((*t)->final(), "gnuplot wrote no output");
    (*t)->commit();
  }
  return warnings;
}

/* A 1, 2 or 5 x 10^k tick step giving at most `ticks` intervals over `range`. */
double nice_step(double range, int ticks) {
  if (!(range > 0)) return 1;
  const double raw = range / ticks;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10 * p;
}

/* A step count with an SI prefix and no rounding: 500000 → "500k", 1500000 → "1.5M", 2e7 → "20M".
 */
std::string si_label(double v) {
  const double a = std::fabs(v);
  const char* suffix = "";
  double scaled = v;
  if (a >= 1e9)
    scaled = v / 1e9, suffix = "G";
  else if (a >= 1e6)
    scaled = v / 1e6, suffix = "M";
  else if (a >= 1e3)
    scaled = v / 1e3, suffix = "k";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g%s", scaled, suffix);
  return buf;
}

bool has_finite(const Table& log, std::size_t column) {
  for (const std::vector<double>& row : log.rows) {
    if (column < row.size() && std::isfinite(row[column])) return true;
  }
  return false;
}

}  // namespace

std::string gnuplot_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

std::string default_condition_colour(const std::string& condition) {
  /* the conditions' colours in kConditions order (core/conditions.h), so a new condition needs no edit here */
  for (std::size_t i = 0; i < kConditions.size(); ++i)
    if (condition == kConditions[i]) return condition_colour(i).hex;
  return "#555555";
}

std::string make_joint_angle_script(const std::vector<JointCurve>& curves, const FigureOptions& o,
                                    const std::string& png_out, const std::string& svg_out) {
  constexpr const char* kWhere = "figure 2";
  if (curves.empty()) throw InputError(kWhere, "expected at least one curve, got none");
  std::vector<std::string> joints;
  std::string head = "set encoding utf8\nset datafile missing 'NaN'\n";
  double xmin = INFINITY, xmax = -INFINITY;
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const JointCurve& jc = curves[c];
    const std::string id = jc.condition + "/" + jc.joint;
    const std::size_t n = jc.x.size();
    if (n < 2 || jc.mean.size() != n || jc.std_dev.size() != n) {
      throw InputError(kWhere, id + ": expected x, mean and std of equal length >= 2, got " +
                                   std::to_string(n) + ", " + std::to_string(jc.mean.size()) +
                                   ", " + std::to_string(jc.std_dev.size()));
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(jc.x[i]) || !std::isfinite(jc.mean[i]) || !std::isfinite(jc.std_dev[i]) ||
          jc.std_dev[i] < 0) {
        throw InputError(
            kWhere, id + ": expected finite x, mean and std >= 0, got x=" + num(jc.x[i]) +
                        " mean=" + num(jc.mean[i]) + " std=" + num(jc.std_dev[i]) + " at sample " +
                        std::to_string(i));
      }
      if (i > 0 && !(jc.x[i] > jc.x[i - 1])) {
        throw InputError(kWhere,
                         id + ": expected increasing x, sample " + std::to_string(i) + " is not");
      }
    }
    xmin = std::min(xmin, jc.x.front());
    xmax = std::max(xmax, jc.x.back());
    if (std::find(joints.begin(), joints.end(), jc.joint) == joints.end())
      joints.push_back(jc.joint);
    /* Columns: x, mean - std, mean + std, mean. */
    head += "$c" + std::to_string(c) + " << EOD\n";
    for (std::size_t i = 0; i < n; ++i) {
      head += num(jc.x[i]) + " " + num(jc.mean[i] - jc.std_dev[i]) + " " +
              num(jc.mean[i] + jc.std_dev[i]) + " " + num(jc.mean[i]) + "\n";
    }
    head += "EOD\n";
  }
  std::string body = multiplot_line(static_cast<int>(joints.size()), o);
  /* the key below the first panel's plot, outside every curve; the same bottom margin everywhere keeps the
     plots one size */
  body += "set xrange [" + num(xmin) + ":" + num(xmax) +
          "]\nset xlabel 'gait cycle [%]'\n"
          "set ylabel 'angle [deg]'\nset grid\nset bmargin 6\n";
  for (std::size_t p = 0; p < joints.size(); ++p) {
    body += "set title " + gnuplot_quote(joints[p]) + "\n";
    body += p == 0 ? "set key below horizontal font ',9'\n" : "unset key\n";
    std::string bands, lines;
    for (std::size_t c = 0; c < curves.size(); ++c) {
      if (curves[c].joint != joints[p]) continue;
      const std::string col =
          gnuplot_quote(curves[c].colour.empty() ? default_condition_colour(curves[c].condition)
                                                 : curves[c].colour);
      const std::string block = "$c" + std::to_string(c);
      /* every band before any line, so that no band covers a mean; the line thin enough that a band of a few
         pixels shows on both sides of it */
      bands += block + " using 1:2:3 with filledcurves fc rgb " + col +
               " fs transparent solid 0.45 noborder notitle, ";
      lines += block + " using 1:4 with lines lc rgb " + col + " lw 1.5 title " +
               gnuplot_quote(curves[c].condition) + ", ";
    }
    std::string plot = bands + lines;
    plot.resize(plot.size() - 2);
    body += "plot " + plot + "\n";
  }
  return for_each_terminal(head, body, o, png_out, svg_out);
}

std::string write_joint_angle_figure(const std::vector<JointCurve>& curves,
                                     const FigureOptions& options) {
  check_options(options, "figure 2");
  make_joint_angle_script(curves, options, "", "");  // validates before any file is touched
  return write_figure(options, [&](const std::string& png, const std::string& svg) {
    return make_joint_angle_script(curves, options, png, svg);
  });
}

std::vector<CurvePanel> default_training_panels() {
  return {
      {"episode return of the reward optimised (mean)", {"rollout/ep_rew_mean"}, "return"},
      {"episode length (mean)", {"rollout/ep_len_mean"}, "steps"},
      {"discriminator accuracy", {"disc/accuracy_expert", "disc/accuracy_policy"}, "accuracy"},
      {"discriminator loss", {"disc/loss"}, "loss"},
      {"discriminator output D (mean)", {"disc/d_expert", "disc/d_policy"}, "D"},
      {"discriminator gradient penalty", {"disc/penalty"}, "penalty"},
      {"PPO gradient norm (mean, before clipping)", {"train/grad_norm"}, "L2 norm"},
  };
}

std::vector<CurvePanel> find_available_panels(const Table& log,
                                              const std::vector<CurvePanel>& panels) {
  std::vector<CurvePanel> out;
  for (const CurvePanel& p : panels) {
    CurvePanel kept = p;
    kept.columns.clear();
    for (const std::string& c : p.columns) {
      const auto it = std::find(log.columns.begin(), log.columns.end(), c);
      if (it != log.columns.end() &&
          has_finite(log, static_cast<std::size_t>(it - log.columns.begin())))
        kept.columns.push_back(c);
    }
    if (!kept.columns.empty()) out.push_back(std::move(kept));
  }
  return out;
}

std::string make_training_curves_script(const Table& log, const std::string& x_column,
                                        const std::vector<CurvePanel>& panels,
                                        const FigureOptions& o, const std::string& png_out,
                                        const std::string& svg_out) {
  constexpr const char* kWhere = "training curves";
  if (log.rows.size() < 2) {
    throw InputError(kWhere,
                     "expected a log with at least 2 rows, got " + std::to_string(log.rows.size()));
  }
  if (panels.empty()) throw InputError(kWhere, "expected at least one panel, got none");
  auto index_of = [&](const std::string& name) {
    const auto it = std::find(log.columns.begin(), log.columns.end(), name);
    if (it == log.columns.end()) throw InputError(kWhere, "the log has no column \"" + name + "\"");
    const std::size_t k = static_cast<std::size_t>(it - log.columns.begin());
    if (!has_finite(log, k))
      throw InputError(kWhere, "column \"" + name + "\" has no finite value");
    return k;
  };
  /* The datablock holds x then every column used, in first-use order. */
  std::vector<std::size_t> used{index_of(x_column)};
  std::map<std::string, int> block_column;
  for (const CurvePanel& p : panels) {
    if (p.columns.empty()) throw InputError(kWhere, "panel \"" + p.title + "\" names no column");
    for (const std::string& c : p.columns) {
      if (block_column.count(c)) continue;
      used.push_back(index_of(c));
      block_column[c] = static_cast<int>(used.size());
    }
  }
  std::string head = "set encoding utf8\nset datafile missing 'NaN'\n$log << EOD\n";
  for (const std::vector<double>& row : log.rows) {
    EXO_DEMAND(row.size() == log.columns.size(), "table rows match its header");
    for (std::size_t k = 0; k < used.size(); ++k) {
      if (k > 0) head += ' ';
      head += num(row[used[k]]);
    }
    head += "\n";
  }
  head += "EOD\n";
  std::string body = multiplot_line(static_cast<int>(panels.size()), o);
  /* a key never covers data: below the plot of a panel with several curves (every panel keeps the same bottom
     margin, so the plots stay the same size), none where the title names the one curve */
  body += "set xlabel " + gnuplot_quote(x_column) +
          "\nset grid\nset bmargin 6\n"
          "set autoscale xfix\n";
  /* At most 5 x tick intervals, labelled exactly with SI prefixes ("500k", "1.5M"): gnuplot's
     '%.0s%c' rounds 1.5M to "2M", so the labels are written here. */
  double xmin = INFINITY, xmax = -INFINITY;
  for (const std::vector<double>& row : log.rows) {
    if (std::isfinite(row[used[0]]))
      xmin = std::min(xmin, row[used[0]]), xmax = std::max(xmax, row[used[0]]);
  }
  if (xmax > xmin) {
    const double step = nice_step(xmax - xmin, 5);
    std::string tics;
    for (double k = std::ceil(xmin / step); k * step <= xmax * (1 + 1e-12); k += 1) {
      const double v = k * step;
      char pos[32];
      std::snprintf(pos, sizeof pos, "%.17g", v);
      tics += std::string(tics.empty() ? "" : ", ") + gnuplot_quote(si_label(v)) + " " + pos;
    }
    body += "set xtics (" + tics + ")\n";
  }
  static const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c",
                                   "#9467bd", "#8c564b", "#ff7f0e"};
  for (const CurvePanel& p : panels) {
    body += "set title " + gnuplot_quote(p.title.empty() ? p.columns[0] : p.title) + "\n";
    body += "set ylabel " + gnuplot_quote(p.ylabel) + "\n";
    body += p.columns.size() > 1 ? "set key below horizontal font ',9'\n" : "unset key\n";
    std::string plot;
    for (std::size_t i = 0; i < p.columns.size(); ++i) {
      plot += std::string(i ? ", " : "") +
              "$log using 1:" + std::to_string(block_column[p.columns[i]]) +
              " with lines lw 2 lc rgb " + gnuplot_quote(kColours[i % 6]) + " title " +
              gnuplot_quote(p.columns[i]);
    }
    body += "plot " + plot + "\n";
  }
  return for_each_terminal(head, body, o, png_out, svg_out);
}

std::string write_training_curves(const Table& log, const std::string& x_column,
                                  const std::vector<CurvePanel>& panels,
                                  const FigureOptions& options) {
  check_options(options, "training curves");
  make_training_curves_script(log, x_column, panels, options, "", "");
  return write_figure(options, [&](const std::string& png, const std::string& svg) {
    return make_training_curves_script(log, x_column, panels, options, png, svg);
  });
}

std::string make_ranked_chart_script(const RankedChart& chart, const FigureOptions& o,
                                     const std::string& png_out, const std::string& svg_out) {
  constexpr const char* kWhere = "ranked chart";
  if (chart.points.empty()) throw InputError(kWhere, "expected at least one point, got none");
  if (std::isinf(chart.reference))
    throw InputError(kWhere, "expected a finite reference or NaN, got " + num(chart.reference));
  /* Columns: x, mean, SD (0 where the SD is NaN: one seed has no spread to show). Points without a mean stay out of
     the data but keep their tic, so that the x position is still the rank. */
  std::string points, selected, paper, tics;
  for (std::size_t i = 0; i < chart.points.size(); ++i) {
    const RankedPoint& p = chart.points[i];
    const std::string x = std::to_string(i + 1);
    if (std::isinf(p.mean) || std::isinf(p.sd) || p.sd < 0) {
      throw InputError(kWhere, p.tic + ": expected a finite or NaN mean and an SD >= 0 or NaN, got mean=" +
                                   num(p.mean) + " sd=" + num(p.sd));
    }
    tics += (tics.empty() ? "" : ", ") + gnuplot_quote(p.tic) + " " + x;
    if (std::isnan(p.mean)) continue;
    points += x + " " + num(p.mean) + " " + num(std::isnan(p.sd) ? 0.0 : p.sd) + "\n";
    if (p.selected) selected += x + " " + num(p.mean) + "\n";
    if (p.paper) paper += x + " " + num(p.mean) + "\n";
  }
  if (points.empty()) throw InputError(kWhere, "expected at least one point with a finite mean, got none");
  std::string head = "set encoding utf8\n$points << EOD\n" + points + "EOD\n";
  if (!selected.empty()) head += "$selected << EOD\n" + selected + "EOD\n";
  if (!paper.empty()) head += "$paper << EOD\n" + paper + "EOD\n";
  std::string body = multiplot_line(1, o);
  body += "set xrange [0.5:" + num(static_cast<double>(chart.points.size()) + 0.5) + "]\n";
  body += "set xtics (" + tics + ") rotate by 45 right font ',9'\nset mxtics 1\n";
  body += "set xlabel " + gnuplot_quote(chart.xlabel) + "\nset ylabel " + gnuplot_quote(chart.ylabel) + "\n";
  /* a margin above and below, so that the best and the worst point are not drawn on the border */
  body += "set offsets 0, 0, graph 0.05, graph 0.05\n";
  body += "set grid ytics\nset key top left font ',10' spacing 1.2 box opaque\n";
  std::string plot = "$points using 1:2:3 with yerrorbars pt 7 ps 1.2 lw 1.5 lc rgb '#1f77b4' title " +
                     gnuplot_quote(chart.point_title);
  if (std::isfinite(chart.reference)) {
    plot += ", " + num(chart.reference) + " with lines dt 2 lw 2 lc rgb '#ff7f0e' title " +
            gnuplot_quote(chart.reference_title);
  }
  /* open marks around the points, distinct shapes so that one point can carry both */
  if (!selected.empty())
    plot += ", $selected using 1:2 with points pt 6 ps 3 lw 2 lc rgb '#2ca02c' title " +
            gnuplot_quote(chart.selected_title);
  if (!paper.empty())
    plot += ", $paper using 1:2 with points pt 4 ps 3.5 lw 2 lc rgb '#d62728' title " +
            gnuplot_quote(chart.paper_title);
  body += "plot " + plot + "\n";
  return for_each_terminal(head, body, o, png_out, svg_out);
}

std::string write_ranked_chart(const RankedChart& chart, const FigureOptions& options) {
  check_options(options, "ranked chart");
  make_ranked_chart_script(chart, options, "", "");  // validates before any file is touched
  return write_figure(options, [&](const std::string& png, const std::string& svg) {
    return make_ranked_chart_script(chart, options, png, svg);
  });
}

std::string make_message_script(const std::string& message, const FigureOptions& o, const std::string& png_out,
                                const std::string& svg_out) {
  if (message.empty()) throw InputError("message figure", "expected a message, got an empty one");
  /* gnuplot draws a page only for a plot command: a constant outside the y range draws nothing, so the page holds
     the label alone (no axes, no border, no key) */
  std::string body = multiplot_line(1, o);
  body += "unset border\nunset tics\nunset key\nunset xlabel\nunset ylabel\nunset title\n";
  body += "set xrange [0:1]\nset yrange [0:1]\n";
  body += "set label 1 " + gnuplot_quote(message) + " at graph 0.5, 0.5 center font ',16'\n";
  body += "plot 2 notitle\n";
  return for_each_terminal("set encoding utf8\n", body, o, png_out, svg_out);
}

std::string write_message_figure(const std::string& message, const FigureOptions& options) {
  check_options(options, "message figure");
  make_message_script(message, options, "", "");
  return write_figure(options, [&](const std::string& png, const std::string& svg) {
    return make_message_script(message, options, png, svg);
  });
}

}  // namespace exo::render
