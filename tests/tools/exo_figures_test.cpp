// End-to-end test of exo-figures on synthetic trajectories (tests/render/synthetic_gait.h): Figure
// 1, Figure 2 and the training curves are written with the requested sizes; bad input exits 2
// naming the problem.
#include <gtest/gtest.h>

#include <cmath>

#include "io/atomic_file.h"
#include "io/csv_log.h"
#include "io/provenance.h"
#include "io/trajectory.h"
#include "io/yaml.h"
#include "render/png.h"
#include "render/synthetic_gait.h"
#include "testing/run_command.h"
#include "testing/scratch_dir.h"

namespace exo::render {
namespace {

model::ModelSpec load_model() {
  return model::make_model_spec(
      io::load_yaml_file(std::string(EXO_SOURCE_DIR) + "/data/models/h0914v3.yaml"));
}

void save(const std::string& path, const std::vector<Trajectory>& episodes) {
  io::Provenance p;
  p.stage = "figures_stage_test";
  io::save_trajectories(path, episodes, p);
}

TEST(FiguresStage, WritesFigure1Figure2AndTrainingCurves) {
  exo::testing::ScratchDir dir;
  const model::ModelSpec spec = load_model();
  /* 3.5 s at 100 Hz: right heel strikes at 0, 1.1, 2.2, 3.3 s; two healthy rollouts out of phase.
   */
  save(dir.file("healthy.h5"), {exo::testing::synthetic_trajectory(spec, {}, 3.5, 0.01),
                                exo::testing::synthetic_trajectory(spec, {}, 3.5, 0.01, 0.3)});
  save(dir.file("patho.h5"), {exo::testing::synthetic_trajectory(spec, {0.35, -0.1}, 3.5, 0.01)});
  save(dir.file("corr.h5"), {exo::testing::synthetic_trajectory(spec, {0.8, -0.03}, 3.5, 0.01)});
  {
    io::CsvLog log =
        io::CsvLog::create(dir.file("log.csv"), {"time/total_timesteps", "rollout/ep_rew_mean"});
    for (int i = 1; i <= 10; ++i) log.append({1000.0 * i, std::sqrt(i)});
  }
  const auto r = exo::testing::run_command(
      exo::testing::bin("exo-figures") + " --healthy " + dir.file("healthy.h5") +
      " --pathological " + dir.file("patho.h5") + " --corrected " + dir.file("corr.h5") +
      " --training-log " + dir.file("log.csv") + " --out " + dir.file("figs") + " --skip-initial 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Node summary = io::parse_yaml(r.output, "exo-figures output");
  const Node& healthy = summary.at("conditions").items().at(0);
  EXPECT_EQ(healthy.at("name").as_string(), "healthy");
  EXPECT_EQ(healthy.at("rollouts_with_strides").as_int(), 2);
  EXPECT_NEAR(healthy.at("filmstrip_stride").items().at(0).as_double(), 1.09, 0.005);
  EXPECT_NE(r.output.find("\"training_panels\": 1"), std::string::npos) << r.output;
  const PngSize f1 = read_png_size(io::read_file(dir.file("figs/figure1.png")));
  EXPECT_EQ(f1.width, 1600);   // 8 frames x 200 px
  EXPECT_EQ(f1.height, 1500);  // 3 rows x 500 px
  const PngSize f2 = read_png_size(io::read_file(dir.file("figs/figure2.png")));
  EXPECT_EQ(f2.width, 1600);
  EXPECT_EQ(f2.height, 800);
  EXPECT_EQ(io::read_file(dir.file("figs/figure2.svg")).rfind("<?xml", 0), 0u);
  EXPECT_EQ(read_png_size(io::read_file(dir.file("figs/training_curves.png"))).height, 360);  // one row of panels
  EXPECT_EQ(io::list_files(dir.file("figs")),
            (std::vector<std::string>{"figure1.png", "figure2.png", "figure2.svg",
                                      "training_curves.png", "training_curves.svg"}));
}

TEST(FiguresStage, BadInputExitsTwoNamingTheProblem) {
  exo::testing::ScratchDir dir;
  const model::ModelSpec spec = load_model();
  auto r = exo::testing::run_command(exo::testing::bin("exo-figures") + " --healthy " +
                                     dir.file("missing.h5") + " --out " + dir.file("figs"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("missing.h5"), std::string::npos) << r.output;
  /* No ground contact at all: no stride to draw. */
  Trajectory flying = exo::testing::synthetic_trajectory(spec, {}, 3.0, 0.02);
  flying.grf_r.values.setZero();
  flying.grf_l.values.setZero();
  save(dir.file("flying.h5"), {flying});
  r = exo::testing::run_command(exo::testing::bin("exo-figures") + " --healthy " +
                                dir.file("flying.h5") + " --out " + dir.file("figs"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("no right stride"), std::string::npos) << r.output;
  r = exo::testing::run_command(exo::testing::bin("exo-figures") + " --frames x --out " +
                                dir.file("f"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

}  // namespace
}  // namespace exo::render
