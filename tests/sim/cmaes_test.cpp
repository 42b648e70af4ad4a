#include "sim/cmaes.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "core/error.h"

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

TEST(Cmaes, RejectsBadInput) {
  CmaesOptions o;
  o.sigma = {0.1};
  EXPECT_THROW(minimize_cmaes(rosenbrock, {3}, {-1}, {1}, o), InputError);
  o.sigma = {0};
  EXPECT_THROW(minimize_cmaes(rosenbrock, {0}, {-1}, {1}, o), InputError);
}

}  // namespace
}  // namespace exo::sim
