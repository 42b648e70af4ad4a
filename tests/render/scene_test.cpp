#include "render/scene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "io/yaml.h"
#include "model/kinematics.h"

namespace exo::render {
namespace {

model::ModelSpec load_model() {
  return model::make_model_spec(
      io::load_yaml_file(std::string(EXO_SOURCE_DIR) + "/data/models/h0914v3.yaml"));
}

TEST(Camera, TargetProjectsToTheImageCentre) {
  const Camera c = make_side_camera({0.3, 0.9, 0}, 1.0, 2.0, 4.0 / 3.0);
  const model::Vec3 p = project(c, 160, 120, c.target);
  EXPECT_NEAR(p[0], 80, 1e-9);
  EXPECT_NEAR(p[1], 60, 1e-9);
  EXPECT_GT(p[2], 0);
  EXPECT_LT(p[2], 1);
}

TEST(Camera, SideViewAxes) {
  /* From the right side (+z): forward (+x) is to the right, up (+y) is up, and nearer points (+z)
   * are less deep. */
  const Camera c = make_side_camera({0, 0.9, 0}, 1.0, 2.0, 1.0, 0.0);
  const model::Vec3 o = project(c, 100, 100, {0, 0.9, 0});
  const model::Vec3 fwd = project(c, 100, 100, {0.1, 0.9, 0});
  const model::Vec3 up = project(c, 100, 100, {0, 1.0, 0});
  const model::Vec3 near = project(c, 100, 100, {0, 0.9, 0.1});
  EXPECT_GT(fwd[0], o[0]);
  EXPECT_NEAR(fwd[1], o[1], 1e-9);
  EXPECT_LT(up[1], o[1]);
  EXPECT_NEAR(up[0], o[0], 1e-9);
  EXPECT_LT(near[2], o[2]);
}

TEST(Camera, ViewWindowFitsTheImage) {
  /* The limiting dimension of the view window reaches exactly the image edge at the target's depth.
   */
  const double aspect = 200.0 / 500.0;
  const Camera c = make_side_camera({0, 0.9, 0}, 1.0, 2.0, aspect, 0.0);
  const model::Vec3 right = project(c, 200, 500, {0.5, 0.9, 0});  // width limits (1.0 / 0.4 > 2.0)
  EXPECT_NEAR(right[0], 200, 1e-6);
  const model::Vec3 top = project(c, 200, 500, {0, 1.9, 0});
  EXPECT_GT(top[1], 0);  // the height fits with room to spare
  /* The matrices are gluLookAt/gluPerspective: the view is a rigid motion (orthonormal rotation
   * part). */
  const Mat4 v = make_view_matrix(c);
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      double d = 0;
      for (int k = 0; k < 3; ++k) d += v[4 * k + a] * v[4 * k + b];
      EXPECT_NEAR(d, a == b ? 1 : 0, 1e-12);
    }
  }
}

TEST(PoseMesh, ContentsFollowTheOptions) {
  const model::ModelSpec spec = load_model();
  Pose pose{model::make_coordinates(spec, {}), {}};
  SceneOptions all;
  const Mesh full = make_pose_mesh(spec, pose, all, 0);
  SceneOptions no_ground = all;
  no_ground.ground = false;
  const Mesh ng = make_pose_mesh(spec, pose, no_ground, 0);
  EXPECT_EQ(full.triangle_count(), ng.triangle_count() + 2);  // the ground is one quad
  EXPECT_GT(full.line_positions.size(), 0u);
  EXPECT_EQ(ng.line_positions.size(), 0u);
  SceneOptions muscles_only = no_ground;
  muscles_only.bones = false;
  const Mesh m = make_pose_mesh(spec, pose, muscles_only, 0);
  EXPECT_GT(m.triangle_count(), 0u);
  EXPECT_LT(m.triangle_count(), ng.triangle_count());
  EXPECT_EQ(full.normals.size(), full.positions.size());
  EXPECT_EQ(full.colours.size(), full.positions.size());
}

TEST(PoseMesh, MusclesUseTheActivationColourAndLieOnTheirPaths) {
  const model::ModelSpec spec = load_model();
  SceneOptions o;
  o.ground = false;
  o.bones = false;
  Pose pose{model::make_coordinates(spec, {{"knee_angle_r", -0.7}}),
            std::vector<double>(spec.muscles.size(), 0)};
  pose.activation[0] = 1;  // hamstrings_r
  const Mesh m = make_pose_mesh(spec, pose, o, 0);
  const Rgb on = activation_colour(1), off = activation_colour(0);
  std::size_t n_on = 0, n_off = 0;
  for (std::size_t v = 0; v < m.colours.size() / 3; ++v) {
    const Rgb c{m.colours[3 * v], m.colours[3 * v + 1], m.colours[3 * v + 2]};
    n_on += c == on;
    n_off += c == off;
  }
  EXPECT_GT(n_on, 0u);
  EXPECT_GT(n_off, 10 * n_on);  // 13 of 14 muscles inactive
  /* Every muscle vertex is within the tube radius of its muscle's polyline. */
  const auto poses = model::compute_body_poses(spec, pose.q);
  std::vector<std::vector<model::Vec3>> paths;
  for (const model::Muscle& mu : spec.muscles)
    paths.push_back(model::compute_path_in_ground(spec, mu, poses));
  for (std::size_t v = 0; v < m.positions.size() / 3; ++v) {
    const double p[3] = {m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]};
    double best = 1e9;
    for (const auto& path : paths) {
      for (std::size_t i = 1; i < path.size(); ++i) {
        double d[3], e[3], dd = 0, de = 0;
        for (int k = 0; k < 3; ++k)
          d[k] = path[i][k] - path[i - 1][k], e[k] = p[k] - path[i - 1][k];
        for (int k = 0; k < 3; ++k) dd += d[k] * d[k], de += d[k] * e[k];
        const double t = std::clamp(de / dd, 0.0, 1.0);
        double dist2 = 0;
        for (int k = 0; k < 3; ++k) dist2 += (e[k] - t * d[k]) * (e[k] - t * d[k]);
        best = std::min(best, std::sqrt(dist2));
      }
    }
    EXPECT_LE(best, kMuscleRadius + 1e-5);
  }
}

TEST(PoseMesh, PelvisOriginFollowsTheCoordinates) {
  const model::ModelSpec spec = load_model();
  const model::Vec3 p = find_pelvis_origin(
      spec, model::make_coordinates(spec, {{"pelvis_tx", 1.25}, {"pelvis_ty", 0.93}}));
  EXPECT_DOUBLE_EQ(p[0], 1.25);
  EXPECT_DOUBLE_EQ(p[1], 0.93);
}

}  // namespace
}  // namespace exo::render
