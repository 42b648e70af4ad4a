#include "io/trajectory.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "core/error.h"
#include "core/rng.h"
#include "io/atomic_file.h"
#include "testing/scratch_dir.h"

namespace exo::io {
namespace {

const std::vector<std::string> kCoords(kTrajectoryCoordinates.begin(),
                                       kTrajectoryCoordinates.end());

Block random_block(Rng& rng, const std::string& units, std::vector<std::string> cols,
                   Eigen::Index n) {
  Block b = make_block(units, std::move(cols), n);
  for (Eigen::Index i = 0; i < b.values.size(); ++i) b.values.data()[i] = rng.normal();
  return b;
}

Trajectory random_episode(Rng& rng, Eigen::Index n, std::int64_t seed, bool fell) {
  Trajectory t;
  t.time = Eigen::VectorXd::LinSpaced(n, 0.0, 0.01 * static_cast<double>(n - 1));
  const std::vector<std::string> muscles = {"hamstrings_r", "soleus_r", "hamstrings_l", "soleus_l"};
  t.q = random_block(rng, "rad|m", kCoords, n);
  t.qdot = random_block(rng, "rad/s|m/s", kCoords, n);
  t.grf_r = random_block(rng, "N", {"x", "y", "z"}, n);
  t.grf_l = random_block(rng, "N", {"x", "y", "z"}, n);
  t.trunk_velocity = random_block(rng, "m/s", {"x", "y", "z"}, n);
  std::vector<std::string> mcols = muscles;
  mcols.push_back("total");
  t.metabolic_power = random_block(rng, "W", mcols, n);
  t.excitation = random_block(rng, "1", muscles, n);
  t.activation = random_block(rng, "1", muscles, n);
  t.exo_torque = random_block(
      rng, "N*m", {"hip_flexion_r", "knee_angle_r", "hip_flexion_l", "knee_angle_l"}, n);
  t.limit_torque = random_block(rng, "N*m", {"hip_flexion_r", "knee_angle_r"}, n);
  t.extra.emplace_back("cop_r", random_block(rng, "m", {"x", "y", "z"}, n));
  t.seed = seed;
  t.fell = fell;
  t.duration = t.time[n - 1];
  return t;
}

void expect_same_block(const Block& a, const Block& b, const std::string& name) {
  EXPECT_EQ(a.units, b.units) << name;
  EXPECT_EQ(a.columns, b.columns) << name;
  ASSERT_EQ(a.values.rows(), b.values.rows()) << name;
  ASSERT_EQ(a.values.cols(), b.values.cols()) << name;
  EXPECT_TRUE(a.values == b.values) << name;  // bit-identical doubles
}

void expect_same(const Trajectory& a, const Trajectory& b) {
  EXPECT_TRUE(a.time == b.time);
  for (const auto& [name, member] : kTrajectoryBlocks)
    expect_same_block(a.*member, b.*member, name);
  ASSERT_EQ(a.extra.size(), b.extra.size());
  for (std::size_t i = 0; i < a.extra.size(); ++i) {
    EXPECT_EQ(a.extra[i].first, b.extra[i].first);
    expect_same_block(a.extra[i].second, b.extra[i].second, a.extra[i].first);
  }
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.fell, b.fell);
  EXPECT_EQ(a.duration, b.duration);
}

Provenance sample_provenance() {
  Provenance p;
  p.stage = "evaluate";
  p.config_hash = "c0ffee";
  p.seed = 3;
  p.git_revision = "deadbeef";
  p.program_version = program_version();
  p.start_time = utc_now_iso8601();
  p.config_yaml = "evaluate:\n  rollouts: 3\n";
  return p;
}

TEST(TrajectoryH5, EpisodeNames) {
  EXPECT_EQ(episode_group_name(0), "episode_000");
  EXPECT_EQ(episode_group_name(42), "episode_042");
  EXPECT_EQ(episode_group_name(1234), "episode_1234");
}

TEST(TrajectoryH5, RoundTripIsBitIdentical) {
  exo::testing::ScratchDir dir;
  Rng rng(11);
  std::vector<Trajectory> eps;
  for (int e = 0; e < 3; ++e) eps.push_back(random_episode(rng, 40 + e, 100 + e, e == 1));
  eps[2].exo_torque = Block{};  // an episode without exoskeleton
  const std::string p = dir.file("rollouts.h5");
  save_trajectories(p, eps, sample_provenance(), "/healthy");
  const std::vector<Trajectory> back = load_trajectories(p, "/healthy");
  ASSERT_EQ(back.size(), 3u);
  for (int e = 0; e < 3; ++e) expect_same(eps[e], back[e]);
  EXPECT_TRUE(back[2].exo_torque.empty());
  const H5Reader r(p);
  EXPECT_EQ(r.read_string_attribute("/", "config_hash"), "c0ffee");
  EXPECT_FALSE(r.exists("/healthy/episode_002/exo_torque"));
  EXPECT_TRUE(load_trajectories(p, "/").empty());  // no episodes at the root
}

TEST(TrajectoryH5, SeveralParentsInOneFile) {
  exo::testing::ScratchDir dir;
  Rng rng(5);
  const std::string p = dir.file("two.h5");
  {
    H5Writer w(p);
    w.set_provenance(sample_provenance());
    write_trajectories(w, {random_episode(rng, 10, 1, false)}, "/healthy");
    write_trajectories(w, {random_episode(rng, 12, 2, false), random_episode(rng, 13, 3, true)},
                       "/corrected");
    w.commit();
  }
  const H5Reader r(p);
  const auto healthy = read_trajectories(r, p, "/healthy");
  const auto corrected = read_trajectories(r, p, "/corrected");
  ASSERT_EQ(healthy.size(), 1u);
  ASSERT_EQ(corrected.size(), 2u);
  EXPECT_EQ(corrected[1].samples(), 13);
  EXPECT_TRUE(corrected[1].fell);
  EXPECT_EQ(corrected[1].seed, 3);
}

TEST(TrajectoryH5, InvalidEpisodeIsNotWritten) {
  exo::testing::ScratchDir dir;
  Rng rng(2);
  Trajectory bad = random_episode(rng, 10, 0, false);
  bad.grf_l.values.conservativeResize(9, 3);
  const std::string p = dir.file("bad.h5");
  try {
    save_trajectories(p, {random_episode(rng, 10, 0, false), bad}, sample_provenance());
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("episode_001"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("grf_l"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(list_files(dir.path().string()).empty());  // atomic: nothing published
}

TEST(TrajectoryH5, ForeignFilesAreCheckedOnRead) {
  exo::testing::ScratchDir dir;
  const std::string p = dir.file("foreign.h5");
  {
    H5Writer w(p);
    w.set_provenance(sample_provenance());
    const std::vector<double> time = {0.0, 0.1, 0.2};
    const std::vector<double> q(2 * 9, 0.5);
    w.write_matrix("/episode_000/time", 3, 1, time.data(), "s", {"time"});
    w.write_matrix("/episode_000/q", 2, 9, q.data(), "rad|m", kCoords);  // 2 rows, 3 times
    w.set_attribute("/episode_000", "seed", std::int64_t{1});
    w.set_attribute("/episode_000", "fell", std::int64_t{0});
    w.set_attribute("/episode_000", "duration", 0.2);
    w.commit();
  }
  try {
    (void)load_trajectories(p);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("foreign.h5"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/episode_000/q: expected 3 rows"), std::string::npos)
        << e.what();
  }
  {
    H5Writer w(p);
    const std::vector<double> time = {0.0, 0.1, 0.2};
    w.write_matrix("/episode_000/time", 3, 1, time.data(), "s", {"time"});
    w.commit();  // no seed/fell/duration
  }
  EXPECT_THROW((void)load_trajectories(p), InputError);
}

TEST(TrajectoryH5, LayoutAsSeenFromH5py) {
  if (std::system("/usr/bin/python3 -c 'import h5py' 2>/dev/null") != 0)
    GTEST_SKIP() << "python3-h5py missing";
  exo::testing::ScratchDir dir;
  Rng rng(7);
  std::vector<Trajectory> eps = {random_episode(rng, 25, 9, false),
                                 random_episode(rng, 30, 10, true)};
  eps[1].q.values(4, 3) = 0.125;
  const std::string p = dir.file("layout.h5");
  save_trajectories(p, eps, sample_provenance());
  const std::string script = dir.file("check.py");
  std::ofstream(script)
      << "import sys, h5py\n"
         "f = h5py.File(sys.argv[1], 'r')\n"
         "assert sorted(f.keys()) == ['episode_000', 'episode_001'], list(f.keys())\n"
         "e = f['episode_001']\n"
         "assert e.attrs['seed'] == 10 and e.attrs['fell'] == 1 and abs(e.attrs['duration'] - "
         "0.29) < 1e-12\n"
         "names = "
         "['time','q','qdot','grf_r','grf_l','trunk_velocity','metabolic_power','excitation',\n"
         "         'activation','exo_torque','limit_torque','cop_r']\n"
         "assert sorted(e.keys()) == sorted(names), sorted(e.keys())\n"
         "for n in names:\n"
         "    d = e[n]\n"
         "    assert d.ndim == 2 and d.shape[0] == 30, (n, d.shape)\n"
         "    assert isinstance(d.attrs['units'], str), n\n"
         "    assert len(d.attrs['columns']) == d.shape[1], n\n"
         "assert e['time'].attrs['units'] == 's' and list(e['time'].attrs['columns']) == ['time']\n"
         "assert list(e['q'].attrs['columns'])[3] == 'hip_flexion_r'\n"
         "assert e['q'][4, 3] == 0.125\n"
         "assert list(e['grf_r'].attrs['columns']) == ['x', 'y', 'z'] and "
         "e['grf_r'].attrs['units'] == 'N'\n"
         "assert list(e['metabolic_power'].attrs['columns'])[-1] == 'total'\n"
         "assert f.attrs['stage'] == 'evaluate'\n";
  EXPECT_EQ(std::system(("/usr/bin/python3 " + script + " " + p).c_str()), 0);
}

}  // namespace
}  // namespace exo::io
