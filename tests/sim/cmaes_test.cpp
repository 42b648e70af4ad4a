#include "sim/cmaes.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <set>
#include <string>

#include "core/error.h"
#include "testing/scratch_dir.h"

namespace exo::sim {
namespace {

double rosenbrock(std::span<const double> x) {
  double f = 0;
  for (std::size_t i = 0; i + 1 < x.size(); ++i)
    f += 100 * std::pow(x[i + 1] - x[i] * x[i], 2) + std::pow(1 - x[i], 2);
  return f;
}

TEST(Cmaes, FindsTheSphereMinimumInsideTheBounds) {
  auto sphere = [](std::span<const double> x) {
    double f = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
      f += std::pow(x[i] - 0.3 * static_cast<double>(i), 2);
    return f;
  };
  CmaesOptions o;
  o.sigma.assign(4, 0.5);
  o.seed = 7;
  o.max_evaluations = 3000;
  const CmaesResult r = minimize_cmaes(sphere, {2, 2, 2, 2}, {-3, -3, -3, -3}, {3, 3, 3, 3}, o);
  EXPECT_LT(r.f, 1e-8);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(r.x[i], 0.3 * static_cast<double>(i), 1e-4);
  EXPECT_LE(r.evaluations, 3000 + 20);
}

TEST(Cmaes, MinimumOnTheBoundWhenTheUnconstrainedOneIsOutside) {
  auto f = [](std::span<const double> x) { return std::pow(x[0] - 5, 2) + std::pow(x[1] + 1, 2); };
  CmaesOptions o;
  o.sigma = {0.3, 0.3};
  o.max_evaluations = 2000;
  const CmaesResult r = minimize_cmaes(f, {0, 0}, {-2, -2}, {2, 2}, o);
  EXPECT_NEAR(r.x[0], 2.0, 1e-3);
  EXPECT_NEAR(r.x[1], -1.0, 1e-3);
  EXPECT_LE(r.x[0], 2.0);
}

TEST(Cmaes, RosenbrockSameResultForAnyThreadCount) {
  CmaesOptions o;
  o.sigma.assign(4, 0.3);
  o.seed = 42;
  o.max_evaluations = 6000;
  const std::vector<double> x0 = {-1, 1.5, 0.5, -0.5}, lo(4, -5), hi(4, 5);
  const CmaesResult one = minimize_cmaes(rosenbrock, x0, lo, hi, o);
  o.threads = 3;
  const CmaesResult three = minimize_cmaes(rosenbrock, x0, lo, hi, o);
  EXPECT_LT(one.f, 1e-6);
  for (double v : one.x) EXPECT_NEAR(v, 1.0, 1e-2);
  ASSERT_EQ(one.x.size(), three.x.size());
  EXPECT_EQ(std::memcmp(one.x.data(), three.x.data(), one.x.size() * sizeof(double)), 0);
  EXPECT_EQ(one.f, three.f);
  EXPECT_EQ(one.evaluations, three.evaluations);
}

TEST(Cmaes, LeavesNoSettingsFileInTheWorkingFolder) {
  /* SimTKmath's c-cmaes writes ./actparcmaes.par on every run; minimize_cmaes removes it again */
  std::filesystem::remove("actparcmaes.par");
  auto f = [](std::span<const double> x) { return x[0] * x[0] + x[1] * x[1]; };
  CmaesOptions o;
  o.sigma.assign(2, 0.5);
  o.seed = 3;
  o.max_evaluations = 50;
  minimize_cmaes(f, {1, 1}, {-2, -2}, {2, 2}, o);
  EXPECT_FALSE(std::filesystem::exists("actparcmaes.par"));
}

TEST(Cmaes, RunsInItsWorkingDirWithoutChangingTheProcesss) {
  /* working_dir: c-cmaes writes actparcmaes.par there (removed again after the call), the
     objective's threads see it as their working directory, the process's stays as it was, and
     the result is the one from the current directory */
  const exo::testing::ScratchDir dir;
  const std::filesystem::path cwd = std::filesystem::current_path();
  std::filesystem::remove("actparcmaes.par");
  std::atomic<bool> file_there{false}, file_here{false};
  std::mutex mutex;
  std::set<std::string> seen_dirs, main_dirs;
  auto f = [&](std::span<const double> x) {
    if (std::filesystem::exists(dir.path() / "actparcmaes.par")) file_there = true;
    if (std::filesystem::exists(cwd / "actparcmaes.par")) file_here = true;
    {
      std::lock_guard<std::mutex> lock(mutex);
      seen_dirs.insert(std::filesystem::current_path().string());
      /* /proc/self/cwd: the main thread's, which must not follow */
      main_dirs.insert(std::filesystem::read_symlink("/proc/self/cwd").string());
    }
    return rosenbrock(x);
  };
  CmaesOptions o;
  o.sigma.assign(3, 0.3);
  o.seed = 5;
  o.max_evaluations = 200;
  o.threads = 2;
  const std::vector<double> x0 = {0.5, 0.5, 0.5}, lo(3, -2), hi(3, 2);
  const CmaesResult here = minimize_cmaes(rosenbrock, x0, lo, hi, o);
  o.working_dir = dir.path().string();
  const CmaesResult there = minimize_cmaes(f, x0, lo, hi, o);
  EXPECT_TRUE(file_there) << "actparcmaes.par in working_dir while the optimizer runs";
  EXPECT_FALSE(file_here);
  EXPECT_EQ(seen_dirs, std::set<std::string>{std::filesystem::canonical(dir.path()).string()});
  EXPECT_EQ(main_dirs, std::set<std::string>{cwd.string()});
  EXPECT_EQ(std::filesystem::current_path(), cwd);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "actparcmaes.par")) << "removed again";
  EXPECT_EQ(here.x, there.x);
  EXPECT_EQ(here.f, there.f);

  o.working_dir = (dir.path() / "missing").string();
  try {
    minimize_cmaes(rosenbrock, x0, lo, hi, o);
    ADD_FAILURE() << "no error for a missing working_dir";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(o.working_dir), std::string::npos) << e.what();
  }
  EXPECT_EQ(std::filesystem::current_path(), cwd);
}

TEST(Cmaes, RejectsBadInput) {
  CmaesOptions o;
  o.sigma = {0.1};
  EXPECT_THROW(minimize_cmaes(rosenbrock, {3}, {-1}, {1}, o), InputError);
  o.sigma = {0};
  EXPECT_THROW(minimize_cmaes(rosenbrock, {0}, {-1}, {1}, o), InputError);
}

}  // namespace
}  // namespace exo::sim
