// A seed campaign (study.configurations; pipeline/campaign.h) through the real runner on the quick_campaign profile:
// every run publishes itself into reports/<profile>/seeds/<configuration>/seed-<N>/ with its policy, its snapshots
// and its log; the summary has every seed's row, the IQM and the probabilities of improvement; `status` tells
// published from running from to do and writes nothing; `verify` reproduces one run or all and the summary, and
// refuses a tampered summary; a run whose run folder is gone is restored from its publication, not retrained; and the
// snapshot at N steps is the policy a run of N steps publishes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "core/node.h"
#include "io/atomic_file.h"
#include "io/checkpoint.h"
#include "io/json.h"
#include "pipeline/folder_lock.h"
#include "testing/run_command.h"
#include "testing/scratch_dir.h"

namespace exo {
namespace {

namespace fs = std::filesystem;
using testing::bin;
using testing::run_command;

std::string args(const std::string& runs, const std::string& reports) {
  return " --config " + std::string(EXO_SOURCE_DIR) + "/pipeline.yaml --profile quick_campaign --runs-dir " + runs +
         " --reports-dir " + reports;
}

std::set<std::string> tree(const std::string& dir) {
  std::set<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    files.insert(e.path().string() + " " + (e.is_regular_file() ? std::to_string(e.file_size()) : "d"));
  return files;
}

/* One story: the three-run campaign it rests on takes about half a minute. */
TEST(Campaign, PublishesEachRunSummarisesVerifiesAndRestores) {
  testing::ScratchDir dir;
  const std::string runs = dir.file("runs"), reports = dir.file("reports");
  const std::string root = reports + "/quick_campaign";
  const auto run = run_command(bin("exo-pipeline") + " run" + args(runs, reports));
  ASSERT_EQ(run.exit_code, 0) << run.output;

  /* each run published in its own folder, with the policy, its snapshots and the log */
  for (const char* r : {"gail/seed-1", "gail/seed-2", "task_only/seed-1"})
    for (const char* f : {"policy.ckpt", "snapshots.ckpt", "log.csv", "metrics.json", "published.lock", "index.html"})
      EXPECT_TRUE(io::file_exists(root + "/seeds/" + r + "/" + f)) << r << "/" << f;
  const io::CheckpointData snaps = io::load_checkpoint(root + "/seeds/gail/seed-1/snapshots.ckpt");
  EXPECT_EQ(snaps.texts.at("snapshots/steps"), "512,1024");

  /* the summary: both configurations, every seed's row, the IQM and P(improvement) with intervals, the pair */
  const Node summary = io::load_json_file(root + "/study.json");
  const Node& configs = summary.at("configurations");
  ASSERT_EQ(configs.items().size(), 2u);
  EXPECT_EQ(configs.items()[0].at("name").as_string(), "gail");
  EXPECT_EQ(configs.items()[0].at("per_run").items().size(), 2u);
  EXPECT_EQ(configs.items()[1].at("per_run").items().size(), 1u);
  const Node& iqm = *configs.items()[0].find_path("conditions.corrected.time.mse.iqm");
  EXPECT_LE(iqm.at("ci").items()[0].as_double(), iqm.at("value").as_double());
  EXPECT_GE(iqm.at("ci").items()[1].as_double(), iqm.at("value").as_double());
  const double p = configs.items()[0].find_path("improvement_over_pathological.time.mse.value")->as_double();
  EXPECT_GE(p, 0.0);
  EXPECT_LE(p, 1.0);
  ASSERT_EQ(summary.at("comparisons").items().size(), 1u);
  EXPECT_EQ(summary.at("comparisons").items()[0].at("second").as_string(), "task_only");
  const std::string md = io::read_file(root + "/study.md");
  EXPECT_NE(md.find("interquartile mean and probability of improvement"), std::string::npos);
  EXPECT_NE(md.find("every training seed"), std::string::npos);

  /* status: read-only; it tells a running run (another process holds its run lock) from the published ones */
  const std::set<std::string> before = tree(dir.path().string());
  const auto st = run_command(bin("exo-pipeline") + " status" + args(runs, reports));
  ASSERT_EQ(st.exit_code, 0) << st.output;
  EXPECT_NE(st.output.find("3 published (0 stale), 0 running"), std::string::npos) << st.output;
  {
    const pipeline::FolderLock held(runs + "/quick_campaign/seeds/gail/seed-2", pipeline::kRunLockFile);
    ASSERT_TRUE(held.held());
    const auto busy = run_command(bin("exo-pipeline") + " status" + args(runs, reports));
    EXPECT_NE(busy.output.find("running    gail_seed-2"), std::string::npos) << busy.output;
    EXPECT_NE(busy.output.find("2 published (0 stale), 1 running"), std::string::npos) << busy.output;
  }
  EXPECT_EQ(tree(dir.path().string()), before);

  /* verify one run, then all with the summary; a tampered summary is refused, naming the number */
  const std::string verify_all = bin("exo-pipeline") + " verify --config " + std::string(EXO_SOURCE_DIR) +
                                 "/pipeline.yaml --profile quick_campaign --reports-dir " + reports;
  const auto one = run_command(verify_all + " --run gail_seed-2");
  ASSERT_EQ(one.exit_code, 0) << one.output;
  EXPECT_NE(one.output.find("verified: 1 of 3 runs"), std::string::npos) << one.output;
  const auto all = run_command(verify_all);
  ASSERT_EQ(all.exit_code, 0) << all.output;
  EXPECT_NE(all.output.find("the study summary"), std::string::npos) << all.output;
  EXPECT_NE(all.output.find("verified: 3 of 3 runs"), std::string::npos) << all.output;
  Node tampered = summary;
  Node& first = tampered.find("configurations")->upd_items()[0];
  first.find("conditions")->find("corrected")->find("time")->find("mse")->set("mean", number_node(123.0));
  io::write_file_atomic(root + "/study.json", io::to_json(tampered, 2) + "\n");
  const auto bad = run_command(verify_all);
  EXPECT_EQ(bad.exit_code, 1) << bad.output;
  EXPECT_NE(bad.output.find("conditions.corrected.time.mse.mean"), std::string::npos) << bad.output;
  const auto none = run_command(verify_all + " --run nosuch_seed-9");
  EXPECT_EQ(none.exit_code, 2) << none.output;

  /* a run folder lost (a fresh clone): the next run restores the publication instead of retraining it */
  fs::remove_all(runs + "/quick_campaign/seeds/task_only");
  const auto again = run_command(bin("exo-pipeline") + " run" + args(runs, reports));
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("restored train from"), std::string::npos) << again.output;
  EXPECT_EQ(again.output.find("train: running"), std::string::npos) << again.output;

  /* a rebuilt exo-train (here: the same one with a byte appended) keeps a finished, unpublished training when it
     replays the first iterations exactly, instead of retraining it */
  const std::string runs2 = dir.file("runs2"), reports2 = dir.file("reports2");
  const auto until = run_command(bin("exo-pipeline") + " run" + args(runs2, reports2) + " --until train");
  ASSERT_EQ(until.exit_code, 0) << until.output;
  const fs::path copy = dir.path() / "rebuilt";
  fs::create_directories(copy / "bin");
  fs::copy(fs::path(EXO_BINARY_DIR) / "lib", copy / "lib", fs::copy_options::recursive);
  {
    /* the runner and the stage executables it lists (each finds its libraries at $ORIGIN/../lib) */
    std::ifstream list(std::string(EXO_BINARY_DIR) + "/bin/exo-stages.list");
    std::vector<std::string> names{"exo-pipeline", "exo-stages.list"};
    for (std::string line; std::getline(list, line);)
      if (!line.empty()) names.push_back(line);
    for (const std::string& n : names) fs::copy_file(fs::path(EXO_BINARY_DIR) / "bin" / n, copy / "bin" / n);
  }
  /* exo-tune and exo-expert rebuilt too: their stages, quick to run, are rerun in a scratch folder and kept when
     the data is the same, so the training downstream of them is not stale by its inputs */
  for (const char* rebuilt : {"exo-train", "exo-tune", "exo-expert"})
    std::ofstream((copy / "bin" / rebuilt).string(), std::ios::app | std::ios::binary) << '\0';
  const auto kept = run_command((copy / "bin" / "exo-pipeline").string() + " run" + args(runs2, reports2));
  ASSERT_EQ(kept.exit_code, 0) << kept.output;
  EXPECT_NE(kept.output.find("train: kept (the first 4 iterations replayed exactly)"), std::string::npos)
      << kept.output;
  for (const char* stage : {"tune_healthy", "expert", "tune_patient", "patient"})
    EXPECT_NE(kept.output.find(std::string(stage) + ": kept (a rerun gave the same data)"), std::string::npos)
        << stage << "\n" << kept.output;
  /* (the replay's own scratch run prints "running (never run)" for the stages upstream of train) */
  for (const char* stage : {"train", "tune_healthy", "expert"})
    EXPECT_EQ(kept.output.find(std::string(stage) + ": running (executable"), std::string::npos)
        << stage << "\n" << kept.output;

  /* the snapshot at 1024 steps is the policy a 1024-step run publishes, array for array */
  const std::string short_runs = dir.file("short"), short_reports = dir.file("short_reports");
  const auto shorter = run_command(bin("exo-pipeline") + " run" + args(short_runs, short_reports) +
                                   " --set training.trainer.total_steps=1024");
  ASSERT_EQ(shorter.exit_code, 0) << shorter.output;
  const io::CheckpointData policy =
      io::load_checkpoint(short_reports + "/quick_campaign/seeds/gail/seed-1/policy.ckpt");
  ASSERT_FALSE(policy.arrays.empty());
  for (const auto& [name, values] : policy.arrays) {
    const auto it = snaps.arrays.find("at_1024/" + name);
    ASSERT_NE(it, snaps.arrays.end()) << name;
    EXPECT_EQ(it->second, values) << name;
  }
}

}  // namespace
}  // namespace exo
