#include "io/csv_log.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "io/atomic_file.h"
#include "testing/scratch_dir.h"

namespace exo::io {
namespace {

TEST(CsvLog, WritesHeaderOnceAndRoundTripsDoublesExactly) {
  exo::testing::ScratchDir dir;
  const std::string p = dir.file("log.csv");
  {
    CsvLog log = CsvLog::create(p, {"time/iterations", "train/approx_kl", "rollout/ep_rew_mean"});
    log.append({1, 0.1 + 0.2, std::nan("")});
    log.append({2, -1e-300, 12345.678});
    EXPECT_EQ(log.rows(), 2);
  }
  const std::string text = read_file(p);
  EXPECT_EQ(text.substr(0, text.find('\n')), "time/iterations,train/approx_kl,rollout/ep_rew_mean");
  EXPECT_EQ(text.find("time/"), text.rfind("time/"));  // header written once
  const CsvTable t = read_csv_log(p);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.columns[1], "train/approx_kl");
  EXPECT_EQ(t.rows[0][1], 0.1 + 0.2);
  EXPECT_TRUE(std::isnan(t.rows[0][2]));
  EXPECT_EQ(t.rows[1][1], -1e-300);
}

TEST(CsvLog, ResumeDropsRowsAfterTheCheckpointAndAppends) {
  exo::testing::ScratchDir dir;
  const std::string p = dir.file("log.csv");
  {
    CsvLog log = CsvLog::create(p, {"a", "b"});
    for (int i = 1; i <= 4; ++i) log.append({double(i), 10.0 * i});
  }
  {
    CsvLog log = CsvLog::resume(p, {"a", "b"}, 2);
    EXPECT_EQ(log.rows(), 2);
    log.append({3, 33});
  }
  const CsvTable t = read_csv_log(p);
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.rows[1], (std::vector<double>{2, 20}));
  EXPECT_EQ(t.rows[2], (std::vector<double>{3, 33}));
}

TEST(CsvLog, ResumeRejectsAnotherHeaderOrTooFewRows) {
  exo::testing::ScratchDir dir;
  const std::string p = dir.file("log.csv");
  { CsvLog::create(p, {"a", "b"}).append({1, 2}); }
  EXPECT_THROW(CsvLog::resume(p, {"a", "c"}, 1), InputError);
  EXPECT_THROW(CsvLog::resume(p, {"a", "b"}, 2), InputError);
  EXPECT_THROW(CsvLog::resume(dir.file("none.csv"), {"a"}, 0), InputError);
  write_file_atomic(dir.file("bad.csv"), "a,b\n1,x\n");
  try {
    read_csv_log(dir.file("bad.csv"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace exo::io
