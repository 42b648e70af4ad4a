#include "io/checkpoint.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/csv_log.h"
#include "rl/toy_envs.h"
#include "rl/trainer.h"
#include "testing/scratch_dir.h"

namespace exo::io {
namespace {

CheckpointData sample() {
  CheckpointData d;
  d.arrays["a"] = {1.0, -0.0, 1e-310, std::numeric_limits<double>::infinity(), 0.1f, 3.141592653589793};
  d.arrays["empty"] = {};
  d.texts["rng"] = std::string("12 34\n\0binary", 13);
  d.texts["format"] = "x/1";
  return d;
}

TEST(Checkpoint, RoundTripIsBitExact) {
  exo::testing::ScratchDir dir;
  const CheckpointData d = sample();
  save_checkpoint(dir.file("c.ckpt"), d);
  const CheckpointData r = load_checkpoint(dir.file("c.ckpt"));
  ASSERT_EQ(r.arrays.size(), 2u);
  for (size_t i = 0; i < d.arrays.at("a").size(); ++i)
    EXPECT_EQ(std::bit_cast<std::uint64_t>(r.arrays.at("a")[i]), std::bit_cast<std::uint64_t>(d.arrays.at("a")[i]));
  EXPECT_TRUE(std::signbit(r.arrays.at("a")[1]));
  EXPECT_EQ(r.texts, d.texts);
  EXPECT_EQ(encode_checkpoint(r), encode_checkpoint(d));  // deterministic bytes
}

TEST(Checkpoint, DamageIsDetectedAndNamesTheFile) {
  exo::testing::ScratchDir dir;
  std::string bytes = encode_checkpoint(sample());
  bytes[20] ^= 1;
  write_file_atomic(dir.file("bad.ckpt"), bytes);
  try {
    load_checkpoint(dir.file("bad.ckpt"));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.ckpt"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("SHA-256"), std::string::npos);
  }
  write_file_atomic(dir.file("short.ckpt"), encode_checkpoint(sample()).substr(0, 30));
  EXPECT_THROW(load_checkpoint(dir.file("short.ckpt")), InputError);
  write_file_atomic(dir.file("other.ckpt"), "hello world, this is not a checkpoint file at all....");
  EXPECT_THROW(load_checkpoint(dir.file("other.ckpt")), InputError);
  EXPECT_THROW(load_checkpoint(dir.file("missing.ckpt")), InputError);
}

/* the whole chain a training stage uses: trainer → snapshot → file → new process state → trainer, with the CSV
   log resumed at the checkpoint's row count */
TEST(Checkpoint, TrainerResumedFromFileEqualsUninterruptedRunAndLogHasNoGap) {
  using namespace exo::rl;
  exo::testing::ScratchDir dir;
  auto envs = [] {
    std::vector<std::unique_ptr<Env>> v;
    PointMassOptions pm;
    pm.horizon = 13;
    for (int i = 0; i < 2; ++i) v.push_back(std::make_unique<PointMassEnv>(pm));
    return v;
  };
  ExpertData ex;
  ex.observations = Eigen::MatrixXd::Random(4, 50);
  ex.next_observations = Eigen::MatrixXd::Random(4, 50);
  TrainerOptions o;
  o.policy.actor_hidden = {8};
  o.policy.critic_hidden = {8};
  o.ppo.n_steps = 32;
  o.ppo.minibatch_size = 16;
  o.ppo.n_epochs = 2;
  o.total_steps = 5 * 64;
  o.gail.enabled = true;
  o.gail.discriminator.hidden = {8};
  o.gail.discriminator.batch_size = 8;
  o.reward_weights = {{"disc", 1.0}, {"distance", 0.5}};

  VecEnv full_env(envs(), 4, 1);
  Trainer full(o, full_env, &ex);
  full.train(nullptr);

  const std::string ckpt = dir.file("last.ckpt"), log = dir.file("log.csv");
  {
    VecEnv env(envs(), 4, 1);
    Trainer t(o, env, &ex);
    CsvLog csv = CsvLog::create(log, t.log_columns());
    t.train([&](const Progress& p, const LogRow& row) {
      csv.append(row.values);
      if (p.iteration == 2) {
        const Snapshot s = t.snapshot();
        save_checkpoint(ckpt, CheckpointData{s.arrays, s.texts});
      }
      return p.iteration < 3;  // "killed" after iteration 3, one row past the checkpoint
    });
  }
  VecEnv env(envs(), 4, 1);
  Trainer t(o, env, &ex);
  const CheckpointData d = load_checkpoint(ckpt);
  t.restore(Snapshot{d.arrays, d.texts});
  CsvLog csv = CsvLog::resume(log, t.log_columns(), t.iteration());
  t.train([&](const Progress&, const LogRow& row) {
    csv.append(row.values);
    return true;
  });
  EXPECT_EQ(t.policy_params(), full.policy_params());
  EXPECT_EQ(t.discriminator_params(), full.discriminator_params());
  const CsvTable table = read_csv_log(log);
  ASSERT_EQ(table.rows.size(), 5u);
  const size_t it = 0, steps = 1;
  ASSERT_EQ(table.columns[it], "time/iterations");
  ASSERT_EQ(table.columns[steps], "time/total_timesteps");
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(table.rows[i][it], static_cast<double>(i + 1));
    EXPECT_EQ(table.rows[i][steps], 64.0 * (i + 1));
  }
}

}  // namespace
}  // namespace exo::io
