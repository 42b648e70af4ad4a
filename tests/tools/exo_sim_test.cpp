// exo-sim (tools/exo_sim.cpp): the trajectory files it writes and its exit status on bad input.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "gait/walker.h"
#include "io/hdf5.h"
#include "io/sto.h"
#include "io/yaml.h"
#include "study/subject.h"

namespace {

const std::string kExe = EXO_BINARY_DIR "/bin/exo-sim";
const std::string kModel = EXO_SOURCE_DIR "/data/models/h0914v3.yaml";

struct Result {
  int rc;
  std::string out, err;
};

Result run(const std::string& args, const std::filesystem::path& dir) {
  const std::string out = (dir / "stdout.txt").string(), err = (dir / "stderr.txt").string();
  const int status = std::system((kExe + " " + args + " > " + out + " 2> " + err).c_str());
  auto slurp = [](const std::string& p) {
    std::ifstream f(p);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  };
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

class ExoSimStage : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("exo_sim_stage_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(ExoSimStage, WritesTrajectoryInTheDesignLayoutAndAJsonSummary) {
  const std::string h5 = (dir_ / "traj.h5").string(), sto = (dir_ / "traj.sto").string();
  const Result r = run("--model " + kModel + " --seconds 0.05 --excitation 0.05,vasti=0.2 --out " +
                           h5 + " --sto " + sto,
                       dir_);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("\"simulated_time\": 0.05"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"real_time_factor\""), std::string::npos);
  EXPECT_NE(r.out.find("\"fell\": false"), std::string::npos);
  exo::io::H5Reader f(h5);
  const auto q = f.read_matrix("/episode_000/q");
  EXPECT_EQ(q.rows, 11u);  // t = 0 plus 10 control steps
  EXPECT_EQ(q.cols, 9u);
  EXPECT_EQ(f.read_columns("/episode_000/q").front(), "pelvis_tilt");
  for (const char* name : {"time", "qdot", "grf_r", "grf_l", "trunk_velocity", "metabolic_power",
                           "excitation", "activation", "exo_torque", "limit_torque"}) {
    const std::string path = std::string("/episode_000/") + name;
    EXPECT_TRUE(f.exists(path)) << name;
    EXPECT_TRUE(f.has_attribute(path, "units")) << name;
  }
  EXPECT_EQ(f.read_matrix("/episode_000/excitation").at(5, 3), 0.2);  // vasti_r
  EXPECT_EQ(f.read_matrix("/episode_000/excitation").at(5, 0), 0.05);
  EXPECT_EQ(f.read_int_attribute("/episode_000", "fell"), 0);
  EXPECT_NEAR(f.read_double_attribute("/episode_000", "duration"), 0.05, 1e-12);
  EXPECT_EQ(f.read_string_attribute("/", "stage"), "exo-sim");
  /* the one episode layout: metabolic_power is the whole-body total, per muscle in muscle_metabolic_power */
  EXPECT_EQ(f.read_columns("/episode_000/metabolic_power"), std::vector<std::string>{"total"});
  for (const char* name : {"force", "com_position", "foot_position", "muscle_metabolic_power", "fiber_length", "cop_r"})
    EXPECT_TRUE(f.exists(std::string("/episode_000/") + name)) << name;
  EXPECT_FALSE(f.exists("/episode_000/gait_state"));  // constant excitations: no reflex controller
  const auto t = exo::io::load_sto(sto);
  ASSERT_EQ(t.columns.size(), 18u + 14u);  // values, speeds, activations
  EXPECT_EQ(t.columns[4], "/jointset/knee_r/knee_angle_r/value");
  EXPECT_EQ(t.columns[9 + 4], "/jointset/knee_r/knee_angle_r/speed");
  ASSERT_EQ(t.time.size(), 11u);
  EXPECT_EQ(t.values[10 * 32 + 4], q.at(10, 4));  // same numbers in both files
}

TEST_F(ExoSimStage, ParDrivesTheReflexController) {
  const std::string h5 = (dir_ / "walk.h5").string();
  const Result r =
      run("--model " + kModel +
              " --par " EXO_SOURCE_DIR "/data/params/gh2010_init.par --seconds 0.5 --out " + h5,
          dir_);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("\"fell\": false"), std::string::npos) << r.out;
  exo::io::H5Reader f(h5);
  const auto u = f.read_matrix("/episode_000/excitation");
  ASSERT_EQ(u.rows, 101u);
  EXPECT_TRUE(f.exists("/episode_000/gait_state"));
  bool varies = false;
  for (std::size_t r2 = 1; r2 < u.rows; ++r2)
    varies |= u.at(r2, 3) != u.at(0, 3);  // vasti_r follows reflexes
  EXPECT_TRUE(varies);
  const Result bad = run("--model " + kModel + " --par " + (dir_ / "none.par").string(), dir_);
  EXPECT_EQ(bad.rc, 2);
  EXPECT_NE(bad.err.find("none.par"), std::string::npos) << bad.err;
}

/* Determinism across executables: the tool and this test link the library in different orders, so they may run
   different out-of-line copies of the same inline functions; with -ffp-contract=off every copy rounds alike and the
   reflex walk is the same to the bit (with contraction on, exo-tune and exo-expert once differed by 1e-9 rad). */
TEST_F(ExoSimStage, TheReflexWalkIsBitIdenticalToTheLibraryInProcess) {
  const std::string h5 = (dir_ / "walk.h5").string(), par = EXO_SOURCE_DIR "/data/params/healthy_tuned.par";
  const Result r = run("--model " + kModel + " --config " EXO_SOURCE_DIR "/pipeline.yaml --par " + par +
                           " --seconds 2 --out " + h5,
                       dir_);
  ASSERT_EQ(r.rc, 0) << r.err;
  const exo::Node root = exo::io::load_yaml_file(EXO_SOURCE_DIR "/pipeline.yaml");
  const auto s = exo::study::load_subject(root, EXO_SOURCE_DIR, "healthy", par, exo::sim::SimOptions{});
  exo::gait::Walker w(*s->model);
  ASSERT_EQ(w.reset(s->controller, s->gains, s->init), exo::sim::SimStatus::kOk);
  const std::array<double, exo::sim::kNumExo> zero{};
  for (int k = 0; k < 400; ++k) ASSERT_EQ(w.step(zero), exo::sim::SimStatus::kOk);
  const exo::io::H5Reader f(h5);
  const auto q = f.read_matrix("/episode_000/q");
  ASSERT_EQ(q.rows, 401u);
  for (int i = 0; i < exo::sim::kNumCoords; ++i) EXPECT_EQ(q.at(400, i), w.outputs().observation[i]) << i;
}

TEST_F(ExoSimStage, MusclesPrintsGeometryAsJson) {
  const Result r =
      run("--model " + kModel + " --pose hip_flexion_r=0.5,knee_angle_r=-0.5 --muscles", dir_);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("\"name\": \"hamstrings_r\""), std::string::npos);
  EXPECT_NE(r.out.find("\"hip_flexion_r\": -0.0658"), std::string::npos) << r.out;
}

TEST_F(ExoSimStage, BadInputExitsTwoNamingTheCulprit) {
  Result r = run("--model " + kModel + " --seconds abc", dir_);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--seconds: expected a number, got \"abc\""), std::string::npos) << r.err;
  r = run("--model " + (dir_ / "missing.yaml").string(), dir_);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("missing.yaml"), std::string::npos) << r.err;
  r = run("--model " + kModel + " --excitation nosuchmuscle=0.1", dir_);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("nosuchmuscle"), std::string::npos) << r.err;
  r = run("--model " + kModel + " --pose knee_angel_r=0.1 --muscles", dir_);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("knee_angel_r"), std::string::npos) << r.err;
  std::ofstream(dir_ / "bad.yaml") << "name: x\nbodies: 3\n";
  r = run("--model " + (dir_ / "bad.yaml").string(), dir_);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("bad.yaml"), std::string::npos) << r.err;
}

}  // namespace
