#include "model/kinematics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "io/yaml.h"
#include "model/model_spec.h"

namespace exo::model {
namespace {

constexpr double kDeg = M_PI / 180;
constexpr double kLengthTol = 1e-3;     // [m], the 1 mm
constexpr double kMomentArmTol = 1e-3;  // [m]

ModelSpec load() {
  return make_model_spec(
      io::load_yaml_file(std::string(EXO_SOURCE_DIR) + "/data/models/h0914v3.yaml"));
}

std::vector<double> pose(const ModelSpec& spec, double hip, double knee, double ankle) {
  return make_coordinates(spec, {{"hip_flexion_r", hip * kDeg},
                                 {"knee_angle_r", knee * kDeg},
                                 {"ankle_angle_r", ankle * kDeg},
                                 {"hip_flexion_l", hip * kDeg},
                                 {"knee_angle_l", knee * kDeg},
                                 {"ankle_angle_l", ankle * kDeg}});
}

/* Moment arm r = −dL/dq by central differences. */
double moment_arm(const ModelSpec& spec, const Muscle& m, std::vector<double> q,
                  const std::string& coord) {
  const std::size_t i = static_cast<std::size_t>(find_coordinate_index(spec, coord));
  const double h = 1e-6;
  q[i] += h;
  const double lp = compute_mtu_length(spec, m, q);
  q[i] -= 2 * h;
  const double lm = compute_mtu_length(spec, m, q);
  return -(lp - lm) / (2 * h);
}

struct Row {
  const char* muscle;
  double hip, knee, ankle;        // pose [deg]
  double length;                  // L_MTU [m]
  double r_hip, r_knee, r_ankle;  // [cm]
};

/* model-spec.md §1.4, "Muscle-tendon lengths and moment arms computed from the H0914v3 geometry".
 */
const Row kTable[] = {
    {"hamstrings", 0, 0, 0, 0.4047, -5.74, -2.92, 0},
    {"hamstrings", 30, -30, 0, 0.4208, -6.58, -3.42, 0},
    {"hamstrings", 20, -60, -20, 0.3922, -6.51, -2.97, 0},
    {"glut_max", 0, 0, 0, 0.2095, -5.57, 0, 0},
    {"glut_max", 30, -30, 0, 0.2363, -4.58, 0, 0},
    {"iliopsoas", 0, 0, 0, 0.2646, 3.56, 0, 0},
    {"iliopsoas", 30, -30, 0, 0.2435, 4.43, 0, 0},
    {"vasti", 0, 0, 0, 0.1812, 0, 3.75, 0},
    {"vasti", 20, -60, -20, 0.2264, 0, 3.98, 0},
    {"gastroc", 0, 0, 0, 0.4504, 0, -2.04, -4.31},
    {"gastroc", 20, -60, -20, 0.4138, 0, -1.60, -4.50},
    {"soleus", 0, 0, 0, 0.2906, 0, 0, -4.18},
    {"soleus", -10, -5, 10, 0.2977, 0, 0, -3.85},
    {"tib_ant", 0, 0, 0, 0.3038, 0, 0, 4.60},
    {"tib_ant", 20, -60, -20, 0.3190, 0, 0, 4.10},
};

TEST(Kinematics, LengthsAndMomentArmsMatchTheSpecTable) {
  const ModelSpec spec = load();
  for (const Row& row : kTable) {
    for (const char* side : {"_r", "_l"}) {
      const std::string name = std::string(row.muscle) + side;
      const Muscle* m = find_muscle(spec, name);
      ASSERT_NE(m, nullptr) << name;
      const std::vector<double> q = pose(spec, row.hip, row.knee, row.ankle);
      const std::string s = side;
      SCOPED_TRACE(name + " at (" + std::to_string(row.hip) + ", " + std::to_string(row.knee) +
                   ", " + std::to_string(row.ankle) + ")");
      EXPECT_NEAR(compute_mtu_length(spec, *m, q), row.length, kLengthTol);
      EXPECT_NEAR(moment_arm(spec, *m, q, "hip_flexion" + s), row.r_hip / 100, kMomentArmTol);
      EXPECT_NEAR(moment_arm(spec, *m, q, "knee_angle" + s), row.r_knee / 100, kMomentArmTol);
      EXPECT_NEAR(moment_arm(spec, *m, q, "ankle_angle" + s), row.r_ankle / 100, kMomentArmTol);
      /* The pelvis coordinates move the whole model rigidly: no moment arm, no length change. */
      EXPECT_NEAR(moment_arm(spec, *m, q, "pelvis_tilt"), 0, 1e-9);
      EXPECT_NEAR(moment_arm(spec, *m, q, "pelvis_tx"), 0, 1e-9);
    }
  }
}

TEST(Kinematics, ChainGeometry) {
  const ModelSpec spec = load();
  std::vector<double> q = make_coordinates(spec, {{"pelvis_ty", 0.9}});
  std::vector<BodyPose> p = compute_body_poses(spec, q);
  auto index = [&](const std::string& n) {
    for (std::size_t i = 0; i < spec.bodies.size(); ++i) {
      if (spec.bodies[i].name == n) return i;
    }
    return spec.bodies.size();
  };
  /* Upright: calcn origin straight below the hip by the thigh and shank lengths and the ankle
   * offset. */
  const BodyPose& calcn = p[index("calcn_r")];
  EXPECT_NEAR(calcn.origin[0], -0.0707 - 0.04877, 1e-12);
  EXPECT_NEAR(calcn.origin[1], 0.9 - 0.0661 - 0.396 - 0.43 - 0.04195, 1e-12);
  EXPECT_NEAR(calcn.origin[2], 0.0835 + 0.00792, 1e-12);
  /* Flexing the hip by 90° swings the knee forward: knee centre at hip + (0.396, 0). */
  q[static_cast<std::size_t>(find_coordinate_index(spec, "hip_flexion_r"))] = M_PI / 2;
  p = compute_body_poses(spec, q);
  const Vec3 knee = to_ground(p[index("tibia_r")], {0, 0, 0});
  EXPECT_NEAR(knee[0], -0.0707 + 0.396, 1e-12);
  EXPECT_NEAR(knee[1], 0.9 - 0.0661, 1e-12);
  /* Pelvis tilt rotates the torso about the pelvis origin (the planar joint's frame). */
  q = make_coordinates(spec, {{"pelvis_tilt", 0.3}, {"pelvis_tx", 0.2}, {"pelvis_ty", 1.0}});
  p = compute_body_poses(spec, q);
  const Vec3 back = to_ground(p[index("torso")], {0, 0, 0});
  EXPECT_NEAR(back[0], 0.2 + std::cos(0.3) * -0.1007 - std::sin(0.3) * 0.0815, 1e-12);
  EXPECT_NEAR(back[1], 1.0 + std::sin(0.3) * -0.1007 + std::cos(0.3) * 0.0815, 1e-12);
  EXPECT_NEAR(p[index("torso")].angle, 0.3, 1e-15);
  EXPECT_NEAR(p[index("calcn_l")].angle, 0.3, 1e-15);
}

}  // namespace
}  // namespace exo::model
