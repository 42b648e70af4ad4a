#include "render/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>

#include "io/yaml.h"
#include "model/kinematics.h"

namespace exo::render {
namespace {

model::ModelSpec load_model() {
  return model::make_model_spec(
      io::load_yaml_file(std::string(EXO_SOURCE_DIR) + "/data/models/h0914v3.yaml"));
}

/* Standard deviation of the luminance of an image [0..255]. */
double luminance_std(const Image& img) {
  double s = 0, s2 = 0;
  const double n = static_cast<double>(img.width) * img.height;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const std::uint8_t* p = img.at(x, y);
      const double l = 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
      s += l, s2 += l * l;
    }
  }
  return std::sqrt(std::max(0.0, s2 / n - (s / n) * (s / n)));
}

bool is_colour(const std::uint8_t* p, const Rgb& c) {
  return p[0] == to_byte(c.r) && p[1] == to_byte(c.g) && p[2] == to_byte(c.b);
}

/* The pixel under a ground point (project() with the frame's camera). */
const std::uint8_t* pixel_at(const Image& img, const Camera& cam, const model::Vec3& p) {
  const model::Vec3 s = project(cam, img.width, img.height, p);
  return img.at(static_cast<int>(std::floor(s[0])), static_cast<int>(std::floor(s[1])));
}

class RendererTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ::unsetenv("DISPLAY");  // headless: OSMesa needs no X server
    spec_ = load_model();
    standing_.q = model::make_coordinates(spec_, {});
    opt_.width = 160;
    opt_.height = 120;
    opt_.camera = make_side_camera({0, 0.9, 0}, 1.0, 2.0, 160.0 / 120.0);
  }
  model::ModelSpec spec_;
  Pose standing_;
  RenderOptions opt_;
  Renderer renderer_;
};

TEST_F(RendererTest, StandingPoseIsNotBlankAndHasTheRequestedSize) {
  const Image img = renderer_.render(spec_, standing_, opt_);
  ASSERT_EQ(img.width, 160);
  ASSERT_EQ(img.height, 120);
  ASSERT_EQ(img.rgba.size(), 160u * 120u * 4u);
  EXPECT_GT(luminance_std(img), 20.0);
  EXPECT_NE(renderer_.describe().find("Mesa"), std::string::npos);
}

TEST_F(RendererTest, JointCentresProjectOntoTheFigureAndFarPixelsAreBackground) {
  opt_.scene.ground = false;  // the background is then the clear colour everywhere off the figure
  const Image img = renderer_.render(spec_, standing_, opt_);
  const auto poses = model::compute_body_poses(spec_, standing_.q);
  std::vector<model::Vec3> points;
  for (const model::Joint& j : spec_.joints) {
    if (j.parent == "ground") continue;
    std::size_t b = 0;
    while (spec_.bodies[b].name != j.parent) ++b;
    points.push_back(
        model::to_ground(poses[b], j.location_in_parent));  // hips, knees, ankles, back
  }
  ASSERT_EQ(points.size(), 7u);
  for (const model::Vec3& p : points) {
    EXPECT_FALSE(is_colour(pixel_at(img, opt_.camera, p), opt_.background))
        << "joint centre at " << p[0] << ", " << p[1] << ", " << p[2];
  }
  /* Far from the model (0.4 m in front of and behind the figure, at knee and head heights):
   * background. */
  for (const model::Vec3& p : {model::Vec3{0.4, 0.5, 0}, model::Vec3{-0.45, 0.5, 0},
                               model::Vec3{0.4, 1.7, 0}, model::Vec3{-0.45, 1.7, 0}}) {
    EXPECT_TRUE(is_colour(pixel_at(img, opt_.camera, p), opt_.background)) << p[0] << ", " << p[1];
  }
  EXPECT_TRUE(is_colour(img.at(0, 0), opt_.background));
  EXPECT_TRUE(is_colour(img.at(159, 119), opt_.background));
  /* Pixel by pixel: every figure pixel lies within the bounding box of the projected model plus a
   * margin. */
  double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
  for (const model::Vec3& p : points) {
    const model::Vec3 s = project(opt_.camera, img.width, img.height, p);
    xmin = std::min(xmin, s[0]), xmax = std::max(xmax, s[0]), ymin = std::min(ymin, s[1]),
    ymax = std::max(ymax, s[1]);
  }
  const double px_per_m = img.height / 2.0;  // the camera fits 2 m in 120 px (height limits here)
  int figure = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      if (is_colour(img.at(x, y), opt_.background)) continue;
      ++figure;
      EXPECT_GT(x,
                xmin - 0.3 * px_per_m);  // heel and pelvis box stay within 0.3 m behind the joints
      EXPECT_LT(x, xmax + 0.3 * px_per_m);   // toes within 0.3 m in front
      EXPECT_GT(y, ymin - 0.9 * px_per_m);   // trunk and head within 0.9 m above the back joint
      EXPECT_LT(y, ymax + 0.12 * px_per_m);  // feet within 0.12 m below the ankle
    }
  }
  EXPECT_GT(figure, 200);
}

TEST_F(RendererTest, MuscleColourFollowsActivation) {
  /* A close-up of the right thigh: vasti_r's middle path point. */
  const auto poses = model::compute_body_poses(spec_, standing_.q);
  const auto path =
      model::compute_path_in_ground(spec_, *model::find_muscle(spec_, "vasti_r"), poses);
  RenderOptions o = opt_;
  o.width = o.height = 64;
  o.camera = make_side_camera(path[1], 0.25, 0.25, 1.0, 0.0);
  Pose off = standing_, on = standing_;
  off.activation.assign(spec_.muscles.size(), 0.0);
  on.activation = off.activation;
  on.activation[3] = 1.0;  // vasti_r
  ASSERT_EQ(spec_.muscles[3].name, "vasti_r");
  const Image a0 = renderer_.render(spec_, off, o), a1 = renderer_.render(spec_, on, o);
  const std::uint8_t* p0 = pixel_at(a0, o.camera, path[1]);
  const std::uint8_t* p1 = pixel_at(a1, o.camera, path[1]);
  EXPECT_GT(p0[2], p0[0] + 40) << "inactive: blue";
  EXPECT_GT(p1[0], p1[2] + 40) << "active: red";
  /* Only muscle pixels change. */
  int changed = 0;
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) changed += std::memcmp(a0.at(x, y), a1.at(x, y), 4) != 0;
  }
  EXPECT_GT(changed, 5);
  EXPECT_LT(changed, 64 * 64 / 4);
}

TEST_F(RendererTest, RenderingTwiceGivesIdenticalBytes) {
  Pose p = standing_;
  p.q = model::make_coordinates(
      spec_, {{"hip_flexion_r", 0.5}, {"knee_angle_r", -0.8}, {"ankle_angle_l", 0.2}});
  p.activation.assign(spec_.muscles.size(), 0.3);
  const Image a = renderer_.render(spec_, p, opt_);
  const Image other_size = renderer_.render(spec_, p, [&] {
    RenderOptions o = opt_;
    o.width = 64;
    o.height = 48;
    return o;
  }());
  EXPECT_EQ(other_size.width, 64);
  const Image b = renderer_.render(spec_, p, opt_);
  EXPECT_EQ(a.rgba, b.rgba);
  Renderer second;
  EXPECT_EQ(second.render(spec_, p, opt_).rgba, a.rgba);
  EXPECT_NE(renderer_.render(spec_, standing_, opt_).rgba, a.rgba);
}

TEST_F(RendererTest, SupersamplingKeepsTheSizeAndSmoothsEdges) {
  opt_.supersample = 3;
  const Image ss = renderer_.render(spec_, standing_, opt_);
  EXPECT_EQ(ss.width, 160);
  EXPECT_EQ(ss.height, 120);
  opt_.supersample = 1;
  const Image plain = renderer_.render(spec_, standing_, opt_);
  /* Anti-aliased edges create colours that a 1x render of the same flat regions lacks; images
   * differ. */
  EXPECT_NE(ss.rgba, plain.rgba);
  EXPECT_GT(luminance_std(ss), 20.0);
}

}  // namespace
}  // namespace exo::render
