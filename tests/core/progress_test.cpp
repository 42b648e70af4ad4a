#include "core/progress.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

namespace exo {
namespace {

std::string read_all(std::FILE* f) {
  std::rewind(f);
  std::string s;
  char buf[512];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) s.append(buf, n);
  return s;
}

TEST(Progress, PlainStreamGetsPeriodicLinesAndAFinalLine) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  Progress p("train", 100, "steps", f, /*plain_interval_s=*/1e9);
  for (int i = 0; i < 100; ++i) p.update(i);  // no line yet: too soon after the start
  p.finish("best 1.5");
  const std::string s = read_all(f);
  EXPECT_EQ(s.find('\r'), std::string::npos);
  EXPECT_NE(s.find("train 100% 100/100 steps"), std::string::npos) << s;
  EXPECT_NE(s.find("| best 1.5"), std::string::npos);
  EXPECT_EQ(std::count(s.begin(), s.end(), '\n'), 1);
  std::fclose(f);
}

TEST(Progress, EtaCountsOnlyThisProcesssWork) {
  /* 10 of 100 done in 60 s: 90 left at the same rate is 540 s */
  EXPECT_DOUBLE_EQ(Progress::eta_s(60, 10, 100, 0), 540);
  /* resumed at 90: 5 done here in 60 s, 5 left -> 60 s (not 60 · 5 / 95) */
  EXPECT_DOUBLE_EQ(Progress::eta_s(60, 95, 100, 90), 60);
  EXPECT_TRUE(std::isnan(Progress::eta_s(3, 90, 100, 90)));  // nothing done here yet
  EXPECT_EQ(Progress::eta_s(60, 100, 100, 0), 0);
}

TEST(Progress, FormatsDurations) {
  EXPECT_EQ(Progress::format_duration(5), "5.0 s");
  EXPECT_EQ(Progress::format_duration(600), "10.0 min");
  EXPECT_EQ(Progress::format_duration(7200), "2.0 h");
}

}  // namespace
}  // namespace exo
