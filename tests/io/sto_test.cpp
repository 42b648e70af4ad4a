// .sto tables: the text OpenSim expects and an exact round trip.
#include "io/sto.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/error.h"

namespace {

exo::io::StoTable make_table() {
  exo::io::StoTable t;
  t.name = "traj";
  t.columns = {"/jointset/hip_r/hip_flexion_r/value", "/jointset/hip_r/hip_flexion_r/speed"};
  for (int r = 0; r < 5; ++r) {
    t.time.push_back(0.005 * r);
    t.values.push_back(std::sin(0.1 * r) / 3.0);
    t.values.push_back(-1e-300 * r + 1.0 / 7.0);
  }
  return t;
}

TEST(Sto, HeaderFollowsOpenSimVersion3) {
  const std::string s = exo::io::format_sto(make_table());
  EXPECT_EQ(s.rfind("traj\nversion=3\n", 0), 0u);
  EXPECT_NE(s.find("nRows=5\n"), std::string::npos);
  EXPECT_NE(s.find("nColumns=3\n"), std::string::npos);
  EXPECT_NE(s.find("inDegrees=no\n"), std::string::npos);
  EXPECT_NE(s.find("endheader\ntime\t/jointset/hip_r/hip_flexion_r/value\t/jointset/hip_r/"
                   "hip_flexion_r/speed\n"),
            std::string::npos);
}

TEST(Sto, RoundTripIsExact) {
  const auto t = make_table();
  const auto back = exo::io::parse_sto(exo::io::format_sto(t), "mem.sto");
  EXPECT_EQ(back.name, t.name);
  EXPECT_EQ(back.columns, t.columns);
  EXPECT_EQ(back.time, t.time);
  EXPECT_EQ(back.values, t.values);  // bit-identical doubles
}

TEST(Sto, FileRoundTrip) {
  const auto dir = std::filesystem::temp_directory_path() / "exo_sto_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "t.sto").string();
  exo::io::save_sto(path, make_table());
  EXPECT_EQ(exo::io::load_sto(path).values, make_table().values);
  std::filesystem::remove_all(dir);
}

TEST(Sto, MalformedRowNamesLine) {
  const std::string text = "x\nversion=1\nendheader\ntime\ta\n0\t1\n0.1\n";
  try {
    exo::io::parse_sto(text, "bad.sto");
    FAIL() << "no error";
  } catch (const exo::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.sto:6"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("expected 2 values, got 1"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(exo::io::parse_sto("x\ntime\n", "nohdr.sto"), exo::InputError);
  EXPECT_THROW(exo::io::parse_sto("x\nendheader\ntime\ta\n0\tabc\n", "num.sto"), exo::InputError);
}

TEST(Sto, ReadsSconeVersion1File) {
  const std::string text =
      "name\nversion=1\nnRows=1\nnColumns=3\ninDegrees=no\nendheader\ntime\tq\tu\n2.25\t-0.03\t1."
      "0\n";
  const auto t = exo::io::parse_sto(text, "scone.sto");
  ASSERT_EQ(t.columns.size(), 2u);
  EXPECT_DOUBLE_EQ(t.time[0], 2.25);
  EXPECT_DOUBLE_EQ(t.values[0], -0.03);
}

}  // namespace
