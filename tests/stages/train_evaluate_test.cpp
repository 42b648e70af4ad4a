// exo-train and exo-evaluate as executables on the project's quick profile: an interrupted training run resumes
// from its last checkpoint and reproduces the uninterrupted run's log up to that checkpoint; evaluate writes the
// three conditions with the same seeds.
#include <gtest/gtest.h>

#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "io/checkpoint.h"
#include "io/hdf5.h"
#include "io/json.h"
#include "io/trajectory.h"
#include "rl/trainer.h"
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
  /* the inputs of train: the expert data, the patient's gains and the sweep's selection (the quick profile trains
     with training.reward: sweep_best; --until runs a stage's ancestors only) */
  for (const char* until : {"expert", "sweep"}) {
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
  const io::CheckpointData ref_policy = io::load_checkpoint(train_dir + "/policy.ckpt");
  const Node ref_figures = io::load_json_file(train_dir + "/summary.json").at("figures");
  fs::remove_all(train_dir);

  /* the log's rows apart from the wall-clock columns (fps, elapsed, the phase seconds) */
  auto cells = [](const std::string& row) {
    std::stringstream ss(row);
    std::vector<std::string> c;
    for (std::string x; std::getline(ss, x, ',');) c.push_back(x);
    return c;
  };
  const std::vector<std::string> header = cells(ref_log[0]);
  auto strip_time = [&](const std::string& row) {
    std::vector<std::string> c = cells(row);
    for (std::size_t k = 0; k < c.size() && k < header.size(); ++k)
      if (rl::is_timing_column(header[k])) c[k] = "";
    std::string out;
    for (const auto& x : c) out += x + ",";
    return out;
  };
  /* a resumed run is the uninterrupted one: every log row and every array and text of policy.ckpt (the seconds
     spent training, counters[4], aside) */
  auto expect_uninterrupted = [&](const char* what) {
    const std::vector<std::string> log = lines(train_dir + "/log.csv");
    ASSERT_EQ(log.size(), ref_log.size()) << what;
    EXPECT_EQ(log[0], ref_log[0]) << what;
    for (std::size_t r = 1; r < log.size(); ++r) EXPECT_EQ(strip_time(log[r]), strip_time(ref_log[r])) << what << " row " << r;
    io::CheckpointData policy = io::load_checkpoint(train_dir + "/policy.ckpt");
    io::CheckpointData want = ref_policy;
    policy.arrays.at("counters").pop_back();
    want.arrays.at("counters").pop_back();
    EXPECT_TRUE(policy.arrays == want.arrays) << what << ": policy.ckpt arrays differ";
    for (const auto& [name, values] : want.arrays)
      EXPECT_TRUE(policy.arrays.count(name) && policy.arrays.at(name) == values) << what << ": " << name;
    EXPECT_EQ(policy.texts, want.texts) << what;
    EXPECT_FALSE(fs::exists(train_dir + "/work")) << what;  // the resume point is dropped once published
  };
  auto wait_then_kill = [&](int rows, const char* signal, const std::string& args) {
    return run_command("(" + bin("exo-train") + common + args + " & p=$!; n=0; while [ $n -lt 3000 ]; do "
                       "[ -f " + train_dir + "/work/log.csv ] && [ $(wc -l < " + train_dir +
                       "/work/log.csv) -ge " + std::to_string(rows + 1) + " ] && break; sleep 0.05; n=$((n+1)); "
                       "done; kill -" + signal + " $p; wait $p)");
  };

  /* interrupted after the second checkpoint: exit 130, no published outputs, a checkpoint in work/ */
  const std::string ckpt = train_dir + "/work/checkpoint.ckpt";
  const auto cut = wait_then_kill(2, "INT", set);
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
  expect_uninterrupted("after SIGINT");
  fs::remove_all(train_dir);

  /* killed (SIGKILL) between checkpoints, which come every 3 iterations: the rerun goes back to the last one,
     cuts the log to it and still ends as the uninterrupted run */
  const std::string every3 = " --set training.trainer.total_steps=8192 --set training.checkpoint_every=3";
  const auto killed = wait_then_kill(4, "KILL", every3);
  EXPECT_NE(killed.exit_code, 0) << killed.output;
  ASSERT_TRUE(fs::exists(ckpt));
  const std::size_t logged = lines(train_dir + "/work/log.csv").size() - 1;
  ASSERT_GE(logged, 4u);
  ASSERT_LT(logged, 8u);
  const auto at = static_cast<std::size_t>(io::load_checkpoint(ckpt).arrays.at("counters").at(0));
  ASSERT_TRUE(at == 3 || at == 6) << at;
  if (at == logged) std::printf("note: the kill came right after checkpoint %zu, not between two\n", at);
  const auto rerun = run_command(bin("exo-train") + common + every3);
  ASSERT_EQ(rerun.exit_code, 0) << rerun.output;
  EXPECT_NE(rerun.output.find("resuming at iteration " + std::to_string(at)), std::string::npos) << rerun.output;
  expect_uninterrupted("after SIGKILL");

  /* stopped during its very last iteration (SIGTERM once the log has 7 of the 8 rows: the stop takes effect after
     the 8th): the checkpoint is the finished run's and the log holds every row. The rerun resumes at the end and runs
     no iteration; its summary is still the run's last row (it was ep_rew_mean 0, ep_len_mean 0, 0 steps/s). A
     signal that lands before the 7th row's stop check stops at 7 instead: tried again, up to 3 times. */
  {
    double stopped_at = 0;
    for (int attempt = 0; attempt < 3 && stopped_at != 8; ++attempt) {
      fs::remove_all(train_dir);
      const auto cut8 = wait_then_kill(7, "TERM", every3);
      EXPECT_EQ(cut8.exit_code, 143) << cut8.output;
      stopped_at = fs::exists(ckpt) ? io::load_checkpoint(ckpt).arrays.at("counters").at(0) : 0;
    }
    ASSERT_EQ(stopped_at, 8) << "no SIGTERM landed in the last iteration in 3 tries";
    EXPECT_EQ(lines(train_dir + "/work/log.csv").size(), 9u);
    const auto end = run_command(bin("exo-train") + common + every3);
    ASSERT_EQ(end.exit_code, 0) << end.output;
    EXPECT_NE(end.output.find("resuming at iteration 8"), std::string::npos) << end.output;
    expect_uninterrupted("resumed at its end");
    const Node figures = io::load_json_file(train_dir + "/summary.json").at("figures");
    for (const char* f : {"ep_rew_mean", "ep_len_mean", "steps", "iterations"})
      EXPECT_EQ(figures.at(f).as_double(), ref_figures.at(f).as_double()) << f;
    EXPECT_GT(figures.at("steps_per_s").as_double(), 0.0);
    EXPECT_NE(figures.at("ep_len_mean").as_double(), 0.0);
  }

  /* the pd_tracking baseline's gains (on validation seeds), then evaluate on the trained policy: 4 conditions × 2
     rollouts with the same seeds */
  const auto pd = run_command(bin("exo-tune-pd") + common);
  ASSERT_EQ(pd.exit_code, 0) << pd.output;
  const auto ev = run_command(bin("exo-evaluate") + common);
  ASSERT_EQ(ev.exit_code, 0) << ev.output;
  const io::H5Reader reader(runs + "/quick/evaluate/rollouts.h5");
  std::vector<std::int64_t> seeds;
  for (const char* c : {"healthy", "pathological", "corrected", "pd_tracking"}) {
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
    else if (std::string(c) == "pd_tracking")
      EXPECT_GE(max_tau, 0.0);  // zero gains are a possible tuning result (no better than no torque)
    else
      EXPECT_EQ(max_tau, 0.0);
  }

  /* a policy.ckpt whose trailer is valid but whose numbers are not: exit 2 (an input error) naming the file, the
     array and the index, or the non-finite action, instead of an abort (134) */
  const std::string policy_file = train_dir + "/policy.ckpt";
  const io::CheckpointData good = io::load_checkpoint(policy_file);
  struct Bad {
    const char* array;
    std::size_t index;
    double value;
    std::string expect;
  };
  for (const Bad& b : {Bad{"policy/params", 17, std::nan(""), "policy.ckpt: policy/params[17] is NaN"},
                       Bad{"obs_norm/var", 4, -1.0, "policy.ckpt: obs_norm/var[4] = -1 is negative"},
                       Bad{"policy/params", 0, 0.0, "policy.ckpt: corrected rollout 0: the policy's action["}}) {
    io::CheckpointData bad = good;
    if (b.value == 0.0) {
      /* finite floats whose sums overflow: every parameter 3e38, every normalised input at its +10 clip */
      for (double& v : bad.arrays.at("policy/params")) v = 3e38;
      for (double& v : bad.arrays.at("obs_norm/mean")) v = -1e6;
    } else {
      bad.arrays.at(b.array).at(b.index) = b.value;
    }
    io::save_checkpoint(policy_file, bad);
    const auto r = run_command(bin("exo-evaluate") + common);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(b.expect), std::string::npos) << r.output;
  }
}

}  // namespace
}  // namespace exo
