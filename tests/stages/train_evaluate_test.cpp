// exo-train and exo-evaluate as executables on the project's quick profile: an interrupted training run resumes
// from its last checkpoint and reproduces the uninterrupted run's log up to that checkpoint; evaluate writes the
// three conditions with the same seeds.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "io/hdf5.h"
#include "io/trajectory.h"
#include "testing/run_command.h"
#include "testing/scratch_dir.h"

namespace exo {
namespace {

namespace fs = std::filesystem;
using testing::bin;
using testing::run_command;

std::vector<std::string> lines(const std::string& path) {
  std::ifstream f(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(f, l);) out.push_back(l);
  return out;
}

TEST(TrainStage, ResumesAfterAnInterruptionAndEvaluates) {
  testing::ScratchDir scratch;
  const std::string runs = scratch.path().string();
  /* EXO_TEST_PIPELINE: another pipeline file in the source folder (e.g. a committed copy while pipeline.yaml is
     being edited) */
  const char* alt = std::getenv("EXO_TEST_PIPELINE");
  const std::string config = alt ? alt : std::string(EXO_SOURCE_DIR) + "/pipeline.yaml";
  const std::string common =
      " --config " + config + " --profile quick --runs-dir " + runs + " --reports-dir " + runs + "/reports";
  /* the inputs of train: the expert data and the patient's gains (--until runs a stage's ancestors only) */
  for (const char* until : {"expert", "tune_patient"}) {
    const auto prep = run_command(bin("exo-pipeline") + " run --until " + until + common);
    ASSERT_EQ(prep.exit_code, 0) << prep.output;
  }
  /* 8 iterations of 1024 steps with a checkpoint after each */
  const std::string set = " --set training.trainer.total_steps=8192 --set training.checkpoint_every=1";
  const std::string train_dir = runs + "/quick/train";
  const auto ref = run_command(bin("exo-train") + common + set);
  ASSERT_EQ(ref.exit_code, 0) << ref.output;
  const std::vector<std::string> ref_log = lines(train_dir + "/log.csv");
  ASSERT_EQ(ref_log.size(), 9u);  // header + 8 iterations
  fs::remove_all(train_dir);

  /* interrupted after the second checkpoint: exit 130, no published outputs, a checkpoint in work/ */
  const std::string ckpt = train_dir + "/work/checkpoint.ckpt";
  const auto cut = run_command("(" + bin("exo-train") + common + set + " & p=$!; n=0; while [ $n -lt 3000 ]; do "
                               "[ -f " + train_dir + "/work/log.csv ] && [ $(wc -l < " + train_dir +
                               "/work/log.csv) -ge 3 ] && break; sleep 0.05; n=$((n+1)); done; kill -INT $p; wait $p)");
  EXPECT_EQ(cut.exit_code, 130) << cut.output;
  EXPECT_FALSE(fs::exists(train_dir + "/policy.ckpt"));
  ASSERT_TRUE(fs::exists(ckpt));
  const std::size_t done_rows = lines(train_dir + "/work/log.csv").size() - 1;
  ASSERT_GE(done_rows, 2u);
  ASSERT_LT(done_rows, 8u);

  const auto again = run_command(bin("exo-train") + common + set);
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("resuming at iteration " + std::to_string(done_rows)), std::string::npos)
      << again.output;
  const std::vector<std::string> log = lines(train_dir + "/log.csv");
  ASSERT_EQ(log.size(), ref_log.size());
  /* identical columns; the rows before the interruption are the uninterrupted run's, bit for bit (apart from
     the wall-clock columns fps and elapsed) */
  EXPECT_EQ(log[0], ref_log[0]);
  auto strip_time = [](const std::string& row) {
    std::stringstream ss(row);
    std::vector<std::string> c;
    for (std::string x; std::getline(ss, x, ',');) c.push_back(x);
    c[2] = c[3] = "";
    std::string out;
    for (const auto& x : c) out += x + ",";
    return out;
  };
  for (std::size_t r = 1; r <= done_rows; ++r) EXPECT_EQ(strip_time(log[r]), strip_time(ref_log[r])) << r;
  EXPECT_TRUE(fs::exists(train_dir + "/policy.ckpt"));
  EXPECT_FALSE(fs::exists(train_dir + "/work"));  // the resume point is dropped once the outputs are published

  /* evaluate on the trained policy: 3 conditions × 2 rollouts with the same seeds */
  const auto ev = run_command(bin("exo-evaluate") + common);
  ASSERT_EQ(ev.exit_code, 0) << ev.output;
  const io::H5Reader reader(runs + "/quick/evaluate/rollouts.h5");
  std::vector<std::int64_t> seeds;
  for (const char* c : {"healthy", "pathological", "corrected"}) {
    const std::vector<Trajectory> eps = io::read_trajectories(reader, "rollouts.h5", std::string("/") + c);
    ASSERT_EQ(eps.size(), 2u) << c;
    for (const Trajectory& t : eps) {
      EXPECT_GT(t.samples(), 10);
      EXPECT_NEAR(t.time[1] - t.time[0], 0.01, 1e-12);  // the policy rate
      EXPECT_EQ(t.q.values.cols(), 9);
      EXPECT_EQ(t.exo_torque.values.cols(), 4);
      EXPECT_EQ(t.activation.values.cols(), 14);
      EXPECT_EQ(t.limit_torque.values.cols(), 6);
    }
    if (seeds.empty()) {
      for (const Trajectory& t : eps) seeds.push_back(t.seed);
    } else {
      for (std::size_t k = 0; k < eps.size(); ++k) EXPECT_EQ(eps[k].seed, seeds[k]) << c;
    }
    const double max_tau = eps[0].exo_torque.values.cwiseAbs().maxCoeff();
    if (std::string(c) == "corrected")
      EXPECT_GT(max_tau, 0.0);
    else
      EXPECT_EQ(max_tau, 0.0);
  }
}

}  // namespace
}  // namespace exo
