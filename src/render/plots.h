// gnuplot figures (gnuplot-iostream pipe to gnuplot-nox; toolchain.md §6): Figure 2 (joint angles
// over the gait cycle, mean ± std band per condition), training curves from the RL CSV log, ranked points with
// error bars (the reward-weight sweep) and text-only message figures. Each
// figure is written as PNG (pngcairo) and SVG by one gnuplot process into hidden temp files that
// are published atomically (io::TempFile::commit), so a reader never sees a half-written figure.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "core/table.h"

namespace exo::render {

/// One condition's curve of one joint over the gait cycle (the metrics stage's
/// gait-cycle-normalised output).
struct JointCurve {
  std::string condition;     ///< "healthy", "pathological", "corrected" (legend text).
  std::string colour;        ///< "#1f77b4"; empty: default_condition_colour(condition).
  std::string joint;         ///< panel name, e.g. "hip_flexion_r" (one panel per distinct joint,
                             ///< first-seen order).
  std::vector<double> x;     ///< gait cycle [%], increasing, typically 0..100.
  std::vector<double> mean;  ///< mean over rollouts [deg].
  std::vector<double>
      std_dev;  ///< standard deviation over rollouts [deg] (>= 0); the band is mean ± std.
};

/// The paper's colours: healthy blue #1f77b4, pathological orange #ff7f0e, corrected green #2ca02c;
/// any other name grey #555555.
std::string default_condition_colour(const std::string& condition);

/// Where and how large a figure is written.
struct FigureOptions {
  std::string png_path;  ///< output PNG (empty: no PNG).
  std::string svg_path;  ///< output SVG (empty: no SVG).
  int width = 1600;      ///< [px] (PNG pixels; SVG user units).
  int height = 800;      ///< [px]
  int columns = 4;       ///< panels per row of the multiplot.
  std::string title;     ///< figure title (empty: none).
  std::string font = "DejaVu Sans,11";
  std::string gnuplot = "gnuplot";  ///< the executable.
};

/// The gnuplot script of Figure 2 for the given curves (datablocks, then the multiplot once per
/// terminal); `png_out` and `svg_out` are the paths gnuplot writes (empty: that terminal is
/// skipped). Throws InputError
/// ("figure 2", ...) for empty input, mismatched array lengths, non-finite values or negative std.
std::string make_joint_angle_script(const std::vector<JointCurve>& curves,
                                    const FigureOptions& options, const std::string& png_out,
                                    const std::string& svg_out);

/// Writes Figure 2 (one panel per joint, degrees over the gait cycle [%], a filled mean ± std band
/// and the mean line per condition, legend in the first panel) to options.png_path and/or svg_path.
/// Returns gnuplot's warnings (normally ""). Throws InputError when the input is invalid or gnuplot
/// fails (with its error text); no output file is then created or replaced.
std::string write_joint_angle_figure(const std::vector<JointCurve>& curves,
                                     const FigureOptions& options);

/// One panel of training curves: several log columns against the same x column.
struct CurvePanel {
  std::string title;  ///< panel title (empty: the first column's name).
  std::vector<std::string>
      columns;         ///< y columns, e.g. {"disc/accuracy_expert", "disc/accuracy_policy"}.
  std::string ylabel;  ///< y axis label (empty: none).
};

/// The panels the report shows by default (columns of rl::Trainer's log): episode reward mean, episode length,
/// discriminator accuracies, loss, outputs D on expert and policy samples, gradient penalty, and the PPO
/// gradient norm.
std::vector<CurvePanel> default_training_panels();

/// The panels restricted to the columns that `log` has with at least one finite value; panels left
/// without a column are dropped (a run without a discriminator has no disc/ columns).
std::vector<CurvePanel> find_available_panels(const Table& log,
                                              const std::vector<CurvePanel>& panels);

/// The gnuplot script of the training curves; NaN entries are missing points. Throws
/// InputError("training curves", ...) naming a column that the log lacks or that has no finite
/// value, or when the log has fewer than 2 rows.
std::string make_training_curves_script(const Table& log, const std::string& x_column,
                                        const std::vector<CurvePanel>& panels,
                                        const FigureOptions& options, const std::string& png_out,
                                        const std::string& svg_out);

/// Writes training curves (x_column, e.g. "time/total_timesteps", on every panel's x axis) like
/// write_joint_angle_figure; returns gnuplot's warnings.
std::string write_training_curves(const Table& log, const std::string& x_column,
                                  const std::vector<CurvePanel>& panels,
                                  const FigureOptions& options);

/// One point of a ranked chart: a mean ± SD at x = its position in RankedChart::points (1-based).
struct RankedPoint {
  std::string tic;      ///< the x tic label, e.g. "v10 g-3 l0 d10".
  double mean = 0;      ///< NaN: no point is drawn (the tic stays), e.g. a point whose every seed failed.
  double sd = 0;        ///< error bar half-width (>= 0); NaN: no bar (one seed).
  bool selected = false;  ///< marked as the selected point.
  bool paper = false;     ///< marked as the paper's point.
};

/// A "ranked points with error bars" chart: points drawn in the given order (best first), each with its tic
/// label, an optional horizontal reference line and marks for the selected and the paper's point.
struct RankedChart {
  std::vector<RankedPoint> points;
  std::string xlabel;
  std::string ylabel;
  std::string point_title = "mean ± SD";  ///< legend text of the points.
  double reference = NAN;                 ///< the reference line's y (NaN: no line).
  std::string reference_title;            ///< its legend text.
  std::string selected_title = "selected";
  std::string paper_title = "paper";
};

/// The gnuplot script of a ranked chart. Throws InputError("ranked chart", ...) for no points, no finite mean, a
/// negative or infinite SD, or an infinite mean.
std::string make_ranked_chart_script(const RankedChart& chart, const FigureOptions& options,
                                     const std::string& png_out, const std::string& svg_out);

/// Writes a ranked chart like write_joint_angle_figure; returns gnuplot's warnings.
std::string write_ranked_chart(const RankedChart& chart, const FigureOptions& options);

/// The gnuplot script of a figure that holds only `message` as centred text (no axes, no data): for a figure
/// whose data was not made, so that its file exists and says why. Throws InputError("message figure", ...) for an
/// empty message.
std::string make_message_script(const std::string& message, const FigureOptions& options,
                                const std::string& png_out, const std::string& svg_out);

/// Writes a message figure like write_joint_angle_figure; returns gnuplot's warnings.
std::string write_message_figure(const std::string& message, const FigureOptions& options);

/// Runs `script` through one gnuplot process (gnuplot-iostream) with its stderr captured in a hidden temp file in
/// `work_dir` (the stage's folder, never the system temp folder: after a kill the runner removes it). Returns
/// gnuplot's messages (warnings such as "empty y range", normally ""); throws InputError("gnuplot",
/// <its messages>) when gnuplot exits with an error status (any error in the script) or cannot be
/// started.
std::string run_gnuplot(const std::string& script, const std::string& work_dir, const std::string& gnuplot = "gnuplot");

/// `s` as a gnuplot single-quoted string literal ('...' with ' doubled).
std::string gnuplot_quote(const std::string& s);

}  // namespace exo::render
