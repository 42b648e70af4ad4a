#include "render/plots.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/csv_log.h"
#include "render/png.h"
#include "testing/scratch_dir.h"

namespace exo::render {
namespace {

constexpr double kPi = 3.14159265358979323846;

/* Synthetic gait-cycle curves: per condition and joint, mean = A sin(2 pi x / 100 + phase) +
 * offset, std const. */
std::vector<JointCurve> synthetic_curves() {
  std::vector<JointCurve> out;
  const char* joints[] = {"pelvis_tilt",  "hip_flexion_r", "hip_flexion_l", "knee_angle_r",
                          "knee_angle_l", "ankle_angle_r", "ankle_angle_l"};
  const char* conditions[] = {"healthy", "pathological", "corrected"};
  for (int j = 0; j < 7; ++j) {
    for (int c = 0; c < 3; ++c) {
      JointCurve jc;
      jc.condition = conditions[c];
      jc.joint = joints[j];
      for (int i = 0; i <= 100; ++i) {
        jc.x.push_back(i);
        jc.mean.push_back((10 + 10 * j) * std::sin(2 * kPi * i / 100 + 0.3 * c + (j % 2) * kPi) -
                          5 * c);
        jc.std_dev.push_back(1.0 + c);
      }
      out.push_back(jc);
    }
  }
  return out;
}

TEST(JointAngleScript, DataBlocksColoursAndBands) {
  FigureOptions o;
  o.width = 900;
  o.height = 500;
  const std::vector<JointCurve> curves = synthetic_curves();
  const std::string s = make_joint_angle_script(curves, o, "/tmp/a.png", "/tmp/it's.svg");
  EXPECT_NE(s.find("set terminal pngcairo size 900,500"), std::string::npos);
  EXPECT_NE(s.find("set output '/tmp/a.png'"), std::string::npos);
  EXPECT_NE(s.find("set output '/tmp/it''s.svg'"), std::string::npos);  // quotes doubled
  EXPECT_NE(s.find("set multiplot layout 2,4"), std::string::npos);     // 7 joints in 4 columns
  EXPECT_NE(s.find("lc rgb '#1f77b4' lw 1.5 title 'healthy'"), std::string::npos);
  EXPECT_NE(s.find("lc rgb '#ff7f0e' lw 1.5 title 'pathological'"), std::string::npos);
  EXPECT_NE(s.find("lc rgb '#2ca02c' lw 1.5 title 'corrected'"), std::string::npos);
  EXPECT_NE(s.find("with filledcurves fc rgb '#1f77b4'"), std::string::npos);
  /* the ± SD bands are translucent and drawn under the mean lines: every band comes before the first line */
  EXPECT_NE(s.find("fs transparent solid"), std::string::npos);
  for (std::size_t plot = s.find("\nplot "); plot != std::string::npos; plot = s.find("\nplot ", plot + 1)) {
    const std::string line = s.substr(plot, s.find('\n', plot + 1) - plot);
    EXPECT_LT(line.rfind("filledcurves"), line.find("with lines")) << line;
  }
  /* the key below the first panel's plot, never inside one */
  EXPECT_NE(s.find("set key below"), std::string::npos);
  EXPECT_EQ(s.find("set key top"), std::string::npos);
  /* Datablock row of curve 0 at x = 25: x, mean - std, mean + std, mean. */
  const double m = 10 * std::sin(2 * kPi * 25 / 100);
  /* to_chars prints the shortest round-trip form: re-parsing gives the exact doubles back. */
  const std::size_t at = s.find("\n25 ", s.find("$c0 << EOD"));
  ASSERT_NE(at, std::string::npos);
  double x, lo, hi, mean;
  ASSERT_EQ(std::sscanf(s.c_str() + at, "\n%lf %lf %lf %lf", &x, &lo, &hi, &mean), 4);
  EXPECT_EQ(lo, m - 1);
  EXPECT_EQ(hi, m + 1);
  EXPECT_EQ(mean, m);
  /* An explicit colour wins over the default. */
  std::vector<JointCurve> one(1, curves[0]);
  one[0].colour = "#123456";
  EXPECT_NE(make_joint_angle_script(one, o, "p.png", "").find("'#123456'"), std::string::npos);
  EXPECT_EQ(make_joint_angle_script(one, o, "p.png", "").find("terminal svg"), std::string::npos);
}

TEST(JointAngleScript, BadCurvesAreInputErrors) {
  FigureOptions o;
  std::vector<JointCurve> c(1, synthetic_curves()[0]);
  EXPECT_THROW(make_joint_angle_script({}, o, "a.png", ""), InputError);
  auto bad = c;
  bad[0].std_dev.pop_back();
  EXPECT_THROW(make_joint_angle_script(bad, o, "a.png", ""), InputError);
  bad = c;
  bad[0].std_dev[4] = -1;
  EXPECT_THROW(make_joint_angle_script(bad, o, "a.png", ""), InputError);
  bad = c;
  bad[0].mean[7] = std::nan("");
  EXPECT_THROW(make_joint_angle_script(bad, o, "a.png", ""), InputError);
  bad = c;
  bad[0].x[5] = bad[0].x[4];
  EXPECT_THROW(make_joint_angle_script(bad, o, "a.png", ""), InputError);
}

TEST(JointAngleFigure, PngHasTheRequestedSizeAndSvgIsWritten) {
  exo::testing::ScratchDir dir;
  FigureOptions o;
  o.png_path = dir.file("fig/figure2.png");
  o.svg_path = dir.file("fig/figure2.svg");
  o.width = 1200;
  o.height = 640;
  o.title = "Figure 2: joint angles over the gait cycle (mean ± std)";
  write_joint_angle_figure(synthetic_curves(), o);
  const PngSize size = read_png_size(io::read_file(o.png_path), o.png_path);
  EXPECT_EQ(size.width, 1200);
  EXPECT_EQ(size.height, 640);
  const std::string svg = io::read_file(o.svg_path);
  EXPECT_TRUE(svg.rfind("<?xml", 0) == 0 || svg.rfind("<svg", 0) == 0) << svg.substr(0, 40);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_NE(svg.find("hip_flexion_r"), std::string::npos);
  /* Published atomically: only the two figures are in the folder, no temp files. */
  EXPECT_EQ(io::list_files(dir.file("fig")),
            (std::vector<std::string>{"figure2.png", "figure2.svg"}));
  /* The PNG is not blank: it has the three condition colours somewhere. */
  const Image img = decode_png(io::read_file(o.png_path));
  bool blue = false, orange = false, green = false;
  for (std::size_t i = 0; i + 3 < img.rgba.size(); i += 4) {
    const int r = img.rgba[i], g = img.rgba[i + 1], b = img.rgba[i + 2];
    blue |= std::abs(r - 0x1f) < 8 && std::abs(g - 0x77) < 8 && std::abs(b - 0xb4) < 8;
    orange |= std::abs(r - 0xff) < 8 && std::abs(g - 0x7f) < 8 && std::abs(b - 0x0e) < 8;
    green |= std::abs(r - 0x2c) < 8 && std::abs(g - 0xa0) < 8 && std::abs(b - 0x2c) < 8;
  }
  EXPECT_TRUE(blue && orange && green);
}

TEST(JointAngleFigure, GnuplotFailureLeavesNoFile) {
  exo::testing::ScratchDir dir;
  FigureOptions o;
  o.png_path = dir.file("f.png");
  o.gnuplot = "/nonexistent/gnuplot";
  EXPECT_THROW(write_joint_angle_figure(synthetic_curves(), o), InputError);
  o.gnuplot = "false";  // a "gnuplot" that exits at once without output (and closes the pipe: no
                        // SIGPIPE death)
  EXPECT_THROW(write_joint_angle_figure(synthetic_curves(), o), InputError);
  EXPECT_TRUE(io::list_files(dir.path().string()).empty());
}

TEST(Gnuplot, ErrorsAreReportedWithGnuplotsMessage) {
  exo::testing::ScratchDir dir;
  const std::string d = dir.path().string();
  try {
    run_gnuplot("set terminal dumb\nplot sin(x) with no_such_style\n", d);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_style"), std::string::npos) << e.what();
  }
  EXPECT_EQ(run_gnuplot("set terminal dumb\nset output '/dev/null'\nplot sin(x)\n", d), "");
  /* Warnings are returned, not thrown. */
  const std::string w = run_gnuplot("set terminal dumb\nset output '/dev/null'\nplot 1\n", d);
  EXPECT_NE(w.find("empty y range"), std::string::npos) << w;
  EXPECT_TRUE(io::list_files(d).empty()) << "the message file is removed";
}

/* While gnuplot runs, its message file is a hidden temp file in the folder it is given (the stage's folder, which
   the runner cleans after a kill), not in the system temp folder, where a killed render used to leave it. */
TEST(Gnuplot, TheMessageFileLivesInTheGivenFolder) {
  exo::testing::ScratchDir dir;
  const std::string d = dir.path().string();
  const std::string listing = run_gnuplot("print system('ls -a " + d + "')\n", d);
  EXPECT_NE(listing.find(".tmp-exo-gnuplot-stderr."), std::string::npos) << listing;
  EXPECT_TRUE(io::list_files(d).empty()) << "and it is gone afterwards";
}

TEST(Gnuplot, QuotingDoublesSingleQuotes) {
  EXPECT_EQ(gnuplot_quote("a'b"), "'a''b'");
  EXPECT_EQ(gnuplot_quote(""), "''");
}

TEST(TrainingCurves, FromACsvLog) {
  exo::testing::ScratchDir dir;
  const std::vector<std::string> cols = {"time/total_timesteps", "rollout/ep_rew_mean",
                                         "rollout/ep_len_mean",  "disc/loss",
                                         "disc/accuracy_expert", "disc/accuracy_policy"};
  {
    io::CsvLog log = io::CsvLog::create(dir.file("log.csv"), cols);
    for (int i = 1; i <= 50; ++i) {
      const double t = 2048.0 * i;
      log.append({t, 100 * (1 - std::exp(-i / 10.0)), 50.0 + i, i == 3 ? std::nan("") : 1.0 / i,
                  0.5 + 0.4 * std::exp(-i / 8.0), 0.5 - 0.3 * std::exp(-i / 8.0)});
    }
  }
  const io::CsvTable table = io::read_csv_log(dir.file("log.csv"));
  FigureOptions o;
  o.png_path = dir.file("curves.png");
  o.svg_path = dir.file("curves.svg");
  o.width = 1000;
  o.height = 400;
  const std::vector<CurvePanel> panels = find_available_panels(table, default_training_panels());
  const std::string s = make_training_curves_script(table, "time/total_timesteps", panels, o, "a.png", "");
  EXPECT_NE(s.find("$log using 1:5 with lines"),
            std::string::npos);                 // accuracy_expert is block column 5
  EXPECT_NE(s.find("NaN"), std::string::npos);  // the missing loss value
  write_training_curves(table, "time/total_timesteps", panels, o);
  const PngSize size = read_png_size(io::read_file(o.png_path));
  EXPECT_EQ(size.width, 1000);
  EXPECT_EQ(size.height, 400);
  EXPECT_EQ(io::read_file(o.svg_path).rfind("<?xml", 0), 0u);
  /* A column the log lacks is an input error naming it. */
  try {
    make_training_curves_script(table, "time/total_timesteps", {{"x", {"disc/r1"}, ""}}, o, "a.png",
                                "");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("disc/r1"), std::string::npos);
  }
}

/* a key never covers data: below the plot of a panel with several curves, none for a panel of one curve, never
   inside a plot; every panel the same bottom margin */
TEST(TrainingCurves, KeysSitBelowThePlotsNeverInside) {
  io::CsvTable log;
  log.columns = {"time/total_timesteps", "disc/accuracy_expert", "disc/accuracy_policy", "disc/loss"};
  for (int i = 1; i <= 20; ++i) log.rows.push_back({100.0 * i, 0.9, 0.1 * (i % 7), 1.0 / i});
  FigureOptions o;
  const std::string s = make_training_curves_script(
      log, "time/total_timesteps",
      {{"accuracy", {"disc/accuracy_expert", "disc/accuracy_policy"}, ""}, {"loss", {"disc/loss"}, ""}}, o,
      "a.png", "");
  const std::size_t acc = s.find("set title 'accuracy'"), loss = s.find("set title 'loss'");
  ASSERT_NE(acc, std::string::npos);
  ASSERT_NE(loss, std::string::npos);
  EXPECT_NE(s.substr(acc, loss - acc).find("set key below"), std::string::npos);
  EXPECT_NE(s.substr(loss).find("unset key"), std::string::npos);
  for (const char* inside : {"key top", "key bottom", "key left", "key right", "key inside"})
    EXPECT_EQ(s.find(inside), std::string::npos) << inside;
  EXPECT_NE(s.find("set bmargin"), std::string::npos);
}

TEST(TrainingCurves, DefaultPanelsShowTheDiscriminatorsOutputsPenaltyAndGradientNorm) {
  std::vector<std::string> columns;
  for (const CurvePanel& p : default_training_panels())
    for (const std::string& c : p.columns) columns.push_back(c);
  for (const char* c : {"disc/d_expert", "disc/d_policy", "disc/penalty", "train/grad_norm"})
    EXPECT_NE(std::find(columns.begin(), columns.end(), c), columns.end()) << c;
}

TEST(TrainingCurves, StepTicksAreLabelledExactly) {
  /* 0 … 2e6 steps: ticks every 500k, labelled without rounding ("1.5M", not gnuplot's "%.0s%c" →
   * "2M") */
  io::CsvTable log;
  log.columns = {"time/total_timesteps", "rollout/ep_len_mean"};
  for (int i = 1; i <= 245; ++i) log.rows.push_back({8192.0 * i, 100.0 + i});
  FigureOptions o;
  const std::string s = make_training_curves_script(
      log, "time/total_timesteps", {{"length", {"rollout/ep_len_mean"}, "steps"}}, o, "a.png", "");
  EXPECT_NE(s.find("set xtics ('500k' 500000, '1M' 1000000, '1.5M' 1500000, '2M' 2000000)"),
            std::string::npos)
      << s.substr(s.find("set xtics"), 120);
  EXPECT_EQ(s.find("%.0s%c"), std::string::npos);
}

TEST(TrainingCurves, AvailablePanelsDropMissingAndEmptyColumns) {
  io::CsvTable log;
  log.columns = {"time/total_timesteps", "rollout/ep_rew_mean", "disc/accuracy_expert"};
  const double nan = std::nan("");
  log.rows = {{1, 2, nan}, {2, 3, nan}, {3, 4, nan}};
  const std::vector<CurvePanel> p = find_available_panels(log, default_training_panels());
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].columns, std::vector<std::string>{"rollout/ep_rew_mean"});
  FigureOptions o;
  /* An all-NaN column is refused by name (gnuplot would fail on a panel without points). */
  try {
    make_training_curves_script(log, "time/total_timesteps", {{"", {"disc/accuracy_expert"}, ""}},
                                o, "a.png", "");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no finite value"), std::string::npos);
  }
  log.rows.resize(1);
  EXPECT_THROW(make_training_curves_script(log, "time/total_timesteps", p, o, "a.png", ""),
               InputError);
}

/* a task-only reward trains without a discriminator: rl::Trainer's log then has no disc/ column (and no
   rollout/r_disc), so the figure has the return, the episode length and the PPO gradient norm, and no empty panel */
TEST(TrainingCurves, ATaskOnlyLogGivesNoDiscriminatorPanel) {
  io::CsvTable log;
  log.columns = {"time/iterations", "time/total_timesteps", "rollout/ep_rew_mean", "rollout/ep_len_mean",
                 "rollout/reward_scale", "rollout/r_velocity", "train/loss", "train/grad_norm"};
  for (int i = 1; i <= 5; ++i) log.rows.push_back({1.0 * i, 8192.0 * i, 10.0 * i, 100.0, 0.01, 0.9, 1.0, 2.0 / i});
  const std::vector<CurvePanel> panels = find_available_panels(log, default_training_panels());
  std::vector<std::string> shown;
  for (const CurvePanel& p : panels) {
    EXPECT_FALSE(p.columns.empty()) << p.title;
    for (const std::string& c : p.columns) shown.push_back(c);
  }
  EXPECT_EQ(shown, (std::vector<std::string>{"rollout/ep_rew_mean", "rollout/ep_len_mean", "train/grad_norm"}));
  const std::string s = make_training_curves_script(log, "time/total_timesteps", panels, FigureOptions{}, "a.png", "");
  EXPECT_EQ(s.find("discriminator"), std::string::npos);
  EXPECT_NE(s.find("set multiplot layout 1,3"), std::string::npos);
}

}  // namespace
}  // namespace exo::render

namespace exo::render {
namespace {

RankedChart ranked_chart() {
  RankedChart c;
  c.points = {{"v10 g-3 l0 d10", 7.25, 0.5, true, false},
              {"v0 g0 l0 d10", 9, NAN, false, false},  // one seed: no bar
              {"v0 g0 l0 d0", NAN, NAN, false, false},  // no result: a tic, no point
              {"v10 g-3 l-0.1 d10", 12.5, 1.5, false, true}};
  c.ylabel = "dissimilarity";
  c.reference = 14.3;
  c.reference_title = "pathological";
  return c;
}

TEST(RankedChartScript, PointsInOrderWithTicsMarksAndReference) {
  FigureOptions o;
  const std::string s = make_ranked_chart_script(ranked_chart(), o, "a.png", "");
  EXPECT_NE(s.find("$points << EOD\n1 7.25 0.5\n2 9 0\n4 12.5 1.5\nEOD\n"), std::string::npos) << s;
  EXPECT_NE(s.find("$selected << EOD\n1 7.25\nEOD\n"), std::string::npos) << s;
  EXPECT_NE(s.find("$paper << EOD\n4 12.5\nEOD\n"), std::string::npos) << s;
  EXPECT_NE(s.find("set xtics ('v10 g-3 l0 d10' 1, 'v0 g0 l0 d10' 2, 'v0 g0 l0 d0' 3, 'v10 g-3 l-0.1 d10' 4)"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("set xrange [0.5:4.5]"), std::string::npos) << s;
  EXPECT_NE(s.find(", 14.3 with lines"), std::string::npos) << s;
  EXPECT_EQ(s.find("svg"), std::string::npos) << "no SVG terminal without an SVG path";
  /* no marks and no line where there is nothing to mark */
  RankedChart plain = ranked_chart();
  for (RankedPoint& p : plain.points) p.selected = p.paper = false;
  plain.reference = NAN;
  const std::string q = make_ranked_chart_script(plain, o, "a.png", "");
  EXPECT_EQ(q.find("$selected"), std::string::npos);
  EXPECT_EQ(q.find("$paper"), std::string::npos);
  EXPECT_EQ(q.find("with lines"), std::string::npos);
}

TEST(RankedChartScript, BadChartsAreInputErrors) {
  FigureOptions o;
  RankedChart c;
  EXPECT_THROW(make_ranked_chart_script(c, o, "a.png", ""), InputError);
  c = ranked_chart();
  for (RankedPoint& p : c.points) p.mean = NAN;
  EXPECT_THROW(make_ranked_chart_script(c, o, "a.png", ""), InputError);
  c = ranked_chart();
  c.points[1].sd = -1;
  EXPECT_THROW(make_ranked_chart_script(c, o, "a.png", ""), InputError);
  c = ranked_chart();
  c.points[0].mean = INFINITY;
  EXPECT_THROW(make_ranked_chart_script(c, o, "a.png", ""), InputError);
  EXPECT_THROW(make_message_script("", o, "a.png", ""), InputError);
}

/* whether some pixel is within 8 of #rrggbb in every channel (antialiased lines keep their colour at the core) */
bool has_colour(const Image& img, int rgb) {
  for (std::size_t i = 0; i + 3 < img.rgba.size(); i += 4)
    if (std::abs(img.rgba[i] - (rgb >> 16)) < 8 && std::abs(img.rgba[i + 1] - ((rgb >> 8) & 0xff)) < 8 &&
        std::abs(img.rgba[i + 2] - (rgb & 0xff)) < 8)
      return true;
  return false;
}

TEST(RankedChart, WritesBothFiguresWithTheMarks) {
  exo::testing::ScratchDir dir;
  FigureOptions o;
  o.png_path = dir.file("r.png");
  o.svg_path = dir.file("r.svg");
  write_ranked_chart(ranked_chart(), o);
  EXPECT_EQ(read_png_size(io::read_file(o.png_path), o.png_path).width, FigureOptions{}.width);
  /* the points' blue, the reference line's orange, the selected mark's green and the paper mark's red */
  const Image img = decode_png(io::read_file(o.png_path));
  EXPECT_TRUE(has_colour(img, 0x1f77b4));
  EXPECT_TRUE(has_colour(img, 0xff7f0e));
  EXPECT_TRUE(has_colour(img, 0x2ca02c));
  EXPECT_TRUE(has_colour(img, 0xd62728));
  EXPECT_NE(io::read_file(o.svg_path).find("v10 g-3 l-0.1 d10"), std::string::npos);
  /* without the marks and the line, their colours are gone */
  RankedChart plain = ranked_chart();
  for (RankedPoint& p : plain.points) p.selected = p.paper = false;
  plain.reference = NAN;
  write_ranked_chart(plain, o);
  const Image bare = decode_png(io::read_file(o.png_path));
  EXPECT_TRUE(has_colour(bare, 0x1f77b4));
  EXPECT_FALSE(has_colour(bare, 0x2ca02c));
  EXPECT_FALSE(has_colour(bare, 0xd62728));
}

TEST(MessageFigure, HoldsTheTextAndNothingElse) {
  exo::testing::ScratchDir dir;
  FigureOptions o;
  o.png_path = dir.file("m.png");
  o.svg_path = dir.file("m.svg");
  const std::string script = make_message_script("nothing to show", o, "m.png", "");
  EXPECT_EQ(script.find("EOD"), std::string::npos) << "no data";
  write_message_figure("nothing to show", o);
  EXPECT_TRUE(io::file_exists(o.png_path));
  EXPECT_NE(io::read_file(o.svg_path).find("nothing to show"), std::string::npos);
  /* every pixel of the PNG is white or grey text: no coloured data */
  const Image img = decode_png(io::read_file(o.png_path));
  for (std::size_t i = 0; i + 3 < img.rgba.size(); i += 4) {
    ASSERT_EQ(img.rgba[i], img.rgba[i + 1]);
    ASSERT_EQ(img.rgba[i + 1], img.rgba[i + 2]);
  }
}

}  // namespace
}  // namespace exo::render
