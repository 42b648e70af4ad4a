#include "render/filmstrip.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/error.h"
#include "io/yaml.h"
#include "model/kinematics.h"

namespace exo::render {
namespace {

model::ModelSpec load_model() {
  return model::make_model_spec(
      io::load_yaml_file(std::string(EXO_SOURCE_DIR) + "/data/models/h0914v3.yaml"));
}

/* q_i(t) = i + 2 t and a(t) = t / 10 sampled every 0.1 s over [0, 1]: linear, so interpolation is
 * exact. */
PoseSeries linear_series() {
  PoseSeries s;
  for (int k = 0; k <= 10; ++k) {
    const double t = 0.1 * k;
    s.time.push_back(t);
    s.q.push_back({0 + 2 * t, 1 + 2 * t, 2 + 2 * t});
    s.activation.push_back({t / 10});
  }
  return s;
}

TEST(SampleStride, EvenFramesOverTheStrideAreInterpolated) {
  const std::vector<Pose> f = sample_stride(linear_series(), 0.25, 0.85, 8);
  ASSERT_EQ(f.size(), 8u);
  for (int k = 0; k < 8; ++k) {
    const double t = 0.25 + 0.6 * k / 8;
    ASSERT_EQ(f[k].q.size(), 3u);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(f[k].q[i], i + 2 * t, 1e-12);
    ASSERT_EQ(f[k].activation.size(), 1u);
    EXPECT_NEAR(f[k].activation[0], t / 10, 1e-12);
  }
}

TEST(SampleStride, BadInputIsAnInputError) {
  PoseSeries s = linear_series();
  EXPECT_THROW(sample_stride(s, 0.5, 0.4, 8), InputError);   // t1 <= t0
  EXPECT_THROW(sample_stride(s, -0.1, 0.5, 8), InputError);  // before the series
  EXPECT_THROW(sample_stride(s, 0.2, 1.5, 8), InputError);   // after it
  EXPECT_THROW(sample_stride(s, 0.2, 0.5, 0), InputError);
  PoseSeries bad = s;
  bad.q.pop_back();
  EXPECT_THROW(sample_stride(bad, 0.2, 0.5, 8), InputError);
  bad = s;
  bad.time[3] = bad.time[2];
  EXPECT_THROW(sample_stride(bad, 0.2, 0.5, 8), InputError);
}

TEST(PoseSeriesFromTrajectory, ColumnsAreMatchedByName) {
  const model::ModelSpec spec = load_model();
  Trajectory t;
  t.time = Eigen::VectorXd::LinSpaced(5, 0.0, 0.4);
  /* q columns in reverse order: the series must come back in spec.coordinates order. */
  std::vector<std::string> qcols(kTrajectoryCoordinates.rbegin(), kTrajectoryCoordinates.rend());
  t.q = make_block("rad|m", qcols, 5);
  std::vector<std::string> mcols;
  for (const model::Muscle& m : spec.muscles) mcols.push_back(m.name);
  t.activation = make_block("1", mcols, 5);
  for (int i = 0; i < 5; ++i) {
    for (int c = 0; c < 9; ++c) t.q.values(i, c) = 10 * i + c;
    for (int m = 0; m < static_cast<int>(mcols.size()); ++m)
      t.activation.values(i, m) = 0.01 * m + i;
  }
  const PoseSeries s = make_pose_series(spec, t);
  ASSERT_EQ(s.time.size(), 5u);
  ASSERT_EQ(s.activation.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    for (std::size_t k = 0; k < spec.coordinates.size(); ++k) {
      const auto it = std::find(qcols.begin(), qcols.end(), spec.coordinates[k].name);
      EXPECT_EQ(s.q[i][k], 10 * i + (it - qcols.begin()));
    }
    EXPECT_DOUBLE_EQ(s.activation[i][2], 0.02 + i);
  }
  /* A frame of it at t = 0.15 interpolates q between samples 1 and 2. */
  const std::vector<Pose> f = sample_stride(s, 0.15, 0.35, 2);
  EXPECT_NEAR(f[0].q[0], 15 + 8, 1e-9);  // pelvis_tilt is reversed column 8
  /* A missing muscle column is an input error naming it. */
  t.activation.columns[0] = "renamed";
  try {
    make_pose_series(spec, t);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(spec.muscles[0].name), std::string::npos) << e.what();
  }
  t.activation = Block{};
  EXPECT_TRUE(make_pose_series(spec, t).activation.empty());
}

TEST(Filmstrip, StrideCaptions) {
  EXPECT_EQ(stride_captions(8),
            (std::vector<std::string>{"0%", "13%", "25%", "38%", "50%", "63%", "75%", "88%"}));
  EXPECT_EQ(stride_captions(1), std::vector<std::string>{"0%"});
}

TEST(Filmstrip, LayoutLabelsAndFollowingCamera) {
  const model::ModelSpec spec = load_model();
  FilmstripOptions o;
  o.frame_width = 40;
  o.frame_height = 100;
  o.supersample = 1;
  o.label_scale = 1;
  std::vector<FilmstripRow> rows(2);
  rows[0].label = "(a) healthy";
  rows[1].label = "";
  for (int f = 0; f < 3; ++f) {
    /* Walking forward 0.4 m per frame: the camera follows, so every frame shows the figure centred.
     */
    const double x = 0.4 * f;
    rows[0].frames.push_back({model::make_coordinates(spec, {{"pelvis_tx", x}}), {}});
    rows[1].frames.push_back(
        {model::make_coordinates(spec, {{"pelvis_tx", x}, {"hip_flexion_r", 0.6}}), {}});
  }
  Renderer r;
  const Image strip = render_filmstrip(r, spec, rows, o);
  ASSERT_EQ(strip.width, 120);
  ASSERT_EQ(strip.height, 200);
  /* Separators at x = 40, 80 and y = 100. */
  EXPECT_TRUE(strip.at(40, 50)[0] == to_byte(o.separator_colour.r) &&
              strip.at(40, 50)[1] == strip.at(40, 50)[0]);
  EXPECT_EQ(strip.at(80, 150)[0], to_byte(o.separator_colour.r));
  EXPECT_EQ(strip.at(20, 100)[0], to_byte(o.separator_colour.r));
  /* The label's first glyph '(' starts at (4, 4): its pixel (3, 0) is ink. No label in row 2. */
  EXPECT_EQ(strip.at(4 + 3, 4)[0], to_byte(o.label_colour.r));
  int dark_row2 = 0;
  for (int y = 100 + 1; y < 100 + 12; ++y) {
    for (int x = 0; x < 40; ++x) dark_row2 += strip.at(x, y)[0] < 60;
  }
  EXPECT_EQ(dark_row2, 0);
  /* A following camera: the first row's three frames are the same picture shifted along the ground,
     so the figure's pixels (columns 12..28 of each frame, above the ground) agree between frames
     (an unmoved camera would see the figure shifted by 20 px). */
  for (int f = 1; f < 3; ++f) {
    int differ = 0;
    for (int y = 15; y < 60; ++y) {
      for (int x = 12; x < 28; ++x)
        differ += std::memcmp(strip.at(x, y), strip.at(40 * f + x, y), 3) != 0;
    }
    EXPECT_LT(differ, 15) << "frame "
                          << f;  // float rounding of the shifted scene may move an edge pixel
  }
  /* The second row differs from the first (hip flexed). */
  int differ = 0;
  for (int y = 0; y < 100; ++y) {
    for (int x = 0; x < 40; ++x)
      differ += std::memcmp(strip.at(x, y), strip.at(x, y + 100), 3) != 0;
  }
  EXPECT_GT(differ, 20);
  /* Captions: ink near each frame's bottom edge only where a caption is given. */
  o.frame_captions = {"0%", "33%"};
  o.caption_scale = 1;
  const Image captioned = render_filmstrip(r, spec, rows, o);
  auto ink_at_bottom = [&](int frame, int row) {
    int ink = 0;
    for (int y = 100 * (row + 1) - 10; y < 100 * (row + 1) - 3; ++y) {
      for (int x = 40 * frame + 1; x < 40 * frame + 39; ++x) {
        ink += captioned.at(x, y)[0] == to_byte(o.label_colour.r) &&
               captioned.at(x, y)[2] == to_byte(o.label_colour.b);
      }
    }
    return ink;
  };
  EXPECT_GT(ink_at_bottom(0, 0), 5);
  EXPECT_GT(ink_at_bottom(1, 1), 5);
  EXPECT_EQ(ink_at_bottom(2, 0), 0);
}

}  // namespace
}  // namespace exo::render
