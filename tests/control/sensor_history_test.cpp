#include "control/sensor_history.h"

#include <gtest/gtest.h>

#include <vector>

namespace exo::control {
namespace {

constexpr double kTol = 1e-12;

TEST(SensorHistory, InterpolatesLinearlyBetweenFrames) {
  SensorHistory h(2, 0.02);
  h.record(0.0, std::vector<double>{1.0, 10.0});
  h.record(0.005, std::vector<double>{3.0, 20.0});
  h.record(0.010, std::vector<double>{7.0, 0.0});
  /* on a frame: that frame's value */
  EXPECT_DOUBLE_EQ(h.value_at(0, 0.005), 3.0);
  /* a quarter of the way from 0.005 to 0.010: 3 + 0.25·4 = 4 */
  EXPECT_NEAR(h.value_at(0, 0.00625), 4.0, kTol);
  EXPECT_NEAR(h.value_at(1, 0.00625), 15.0, kTol);
  /* halfway between the first two */
  EXPECT_NEAR(h.value_at(0, 0.0025), 2.0, kTol);
}

TEST(SensorHistory, ClampsOutsideTheStoredRange) {
  SensorHistory h(1, 0.02);
  h.record(0.0, std::vector<double>{5.0});
  /* before the first frame (t − delay < 0 at the start): the oldest value */
  EXPECT_EQ(h.value_at(0, -0.02), 5.0);
  h.record(0.005, std::vector<double>{6.0});
  EXPECT_EQ(h.value_at(0, -1.0), 5.0);
  /* after the newest: the newest value */
  EXPECT_EQ(h.value_at(0, 0.5), 6.0);
}

TEST(SensorHistory, SameTimeReplacesNewestFrame) {
  SensorHistory h(1, 0.01);
  h.record(0.0, std::vector<double>{1.0});
  h.record(0.005, std::vector<double>{2.0});
  h.record(0.005, std::vector<double>{4.0});
  EXPECT_EQ(h.frame_count(), 2u);
  EXPECT_EQ(h.value_at(0, 0.005), 4.0);
  EXPECT_NEAR(h.value_at(0, 0.0025), 2.5, kTol);
}

TEST(SensorHistory, PrunesOnlyWhatNoDelayedReadNeeds) {
  const double horizon = 0.02;
  SensorHistory h(1, horizon);
  double dt = 0.005;
  for (int k = 0; k <= 1000; ++k) {
    double t = k * dt;
    h.record(t, std::vector<double>{static_cast<double>(k)});
    /* a read at exactly t − horizon and just after still interpolates between real frames */
    if (k >= 4) {
      EXPECT_NEAR(h.value_at(0, t - horizon), k - 4.0, 1e-9) << "k=" << k;
      EXPECT_NEAR(h.value_at(0, t - horizon + 0.5 * dt), k - 3.5, 1e-9) << "k=" << k;
    }
  }
  /* bounded: a few frames beyond horizon / dt, not the whole run */
  EXPECT_LE(h.frame_count(), 8u);
  EXPECT_LE(h.oldest_time(), 1000 * dt - horizon);
}

TEST(SensorHistory, GrowsWhenStepsAreFinerThanExpected) {
  /* 1e-4 s steps: 200+ frames inside a 20 ms horizon, beyond the initial ring capacity */
  SensorHistory h(1, 0.02);
  for (int k = 0; k <= 600; ++k) h.record(k * 1e-4, std::vector<double>{2.0 * k});
  EXPECT_GE(h.frame_count(), 200u);
  /* value at t − 20 ms = frame 400 */
  EXPECT_NEAR(h.value_at(0, 0.06 - 0.02), 800.0, 1e-6);
  EXPECT_NEAR(h.value_at(0, 0.04005), 801.0, 1e-6);
}

TEST(SensorHistory, ClearEmpties) {
  SensorHistory h(3, 0.01);
  h.record(1.0, std::vector<double>{1, 2, 3});
  EXPECT_FALSE(h.empty());
  h.clear();
  EXPECT_TRUE(h.empty());
  h.record(0.0, std::vector<double>{4, 5, 6});
  EXPECT_EQ(h.value_at(2, 0.0), 6.0);
}

}  // namespace
}  // namespace exo::control
