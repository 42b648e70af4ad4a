// bench_render_speed: OSMesa (llvmpipe) frame times of the H0914v3 model, PNG encoding time, a
// 3-row filmstrip and the gnuplot Figure 2, on a synthetic gait (sinusoidal joint angles, feet kept
// on the ground; NOT a simulation result). Prints one line per measurement; with an output folder
// it also writes filmstrip.png, figure2.png/.svg and pose.png there for a visual check.
//
//   build/bench/bench_render_speed [OUT_DIR]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "io/atomic_file.h"
#include "io/yaml.h"
#include "model/kinematics.h"
#include "render/filmstrip.h"
#include "render/plots.h"
#include "render/png.h"
#include "render/renderer.h"
#include "render/synthetic_gait.h"

namespace {

using exo::model::ModelSpec;
constexpr double kPi = 3.14159265358979323846;

exo::render::Pose synthetic_pose(const ModelSpec& spec, double phi, double knee, double bias) {
  return exo::testing::synthetic_pose(spec, phi, {knee, bias});
}

template <class F>
double best_ms(int reps, F f) {
  double best = 1e30;
  for (int i = 0; i < reps; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(
        best,
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string out_dir = argc > 1 ? argv[1] : "";
  if (argc > 2 || out_dir.rfind("-", 0) == 0) {
    const bool help = out_dir == "--help" || out_dir == "-h";
    std::fputs("bench_render_speed: OSMesa frame and figure times on a synthetic gait.\n"
               "usage: bench_render_speed [DIR]   (DIR: also write the sample figures there)\n",
               help ? stdout : stderr);
    return help ? 0 : 2;
  }
  const ModelSpec spec = exo::model::make_model_spec(
      exo::io::load_yaml_file(std::string(EXO_SOURCE_DIR) + "/data/models/h0914v3.yaml"));
  const auto t_ctx = std::chrono::steady_clock::now();
  exo::render::Renderer renderer;
  std::printf(
      "context creation: %.1f ms (%s)\n",
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_ctx).count(),
      renderer.describe().c_str());
  const exo::render::Pose pose = synthetic_pose(spec, 0.3, 1.0, 0.0);
  const exo::render::Mesh mesh = exo::render::make_pose_mesh(spec, pose, {}, 0);
  std::printf("mesh: %zu triangles, %zu grid lines; build %.3f ms\n", mesh.triangle_count(),
              mesh.line_positions.size() / 6,
              best_ms(20, [&] { (void)exo::render::make_pose_mesh(spec, pose, {}, 0); }));
  for (auto [w, h, ss] : {std::array<int, 3>{1600, 500, 1},
                          {1600, 500, 2},
                          {200, 500, 1},
                          {200, 500, 2},
                          {800, 600, 1},
                          {160, 120, 1}}) {
    exo::render::RenderOptions o;
    o.width = w, o.height = h, o.supersample = ss;
    o.camera = exo::render::make_side_camera({0.4, 0.9, 0}, 1.0, 2.0, static_cast<double>(w) / h);
    exo::render::Image img;
    renderer.render_mesh(mesh, o);  // warm-up at this size
    const double ms = best_ms(10, [&] { img = renderer.render_mesh(mesh, o); });
    const double png_ms = best_ms(5, [&] { (void)exo::render::encode_png(img, {2}); });
    std::printf(
        "frame %4dx%-4d supersample %d: %7.2f ms (best of 10, incl. readback/flip/downsample); "
        "PNG level 2: %6.2f ms, %zu bytes\n",
        w, h, ss, ms, png_ms, exo::render::encode_png(img, {2}).size());
  }
  /* Figure 1 layout: 3 rows x 8 frames of 200 x 500 (1600 x 1500), supersample 2. */
  std::vector<exo::render::FilmstripRow> rows(3);
  const char* labels[] = {"(a) healthy", "(b) pathological", "(c) corrected"};
  const double knee[] = {1.0, 0.35, 0.8}, bias[] = {0.0, -0.1, -0.03};
  for (int r = 0; r < 3; ++r) {
    rows[r].label = labels[r];
    for (int f = 0; f < 8; ++f)
      rows[r].frames.push_back(synthetic_pose(spec, f / 8.0, knee[r], bias[r]));
  }
  exo::render::Image strip;
  const double strip_ms =
      best_ms(3, [&] { strip = exo::render::render_filmstrip(renderer, spec, rows); });
  std::printf(
      "filmstrip %dx%d (3 rows x 8 frames of 200x500, supersample 2): %.1f ms = %.2f ms per "
      "frame\n",
      strip.width, strip.height, strip_ms, strip_ms / 24);
  std::vector<exo::render::FilmstripRow> one(rows.begin(), rows.begin() + 1);
  const double one_ms =
      best_ms(3, [&] { (void)exo::render::render_filmstrip(renderer, spec, one); });
  std::printf("filmstrip 1600x500 (1 row x 8 frames, supersample 2): %.1f ms = %.2f ms per frame\n",
              one_ms, one_ms / 8);

  /* Figure 2 from synthetic curves: the joint angles of the three synthetic gaits, +-1 deg bands.
   */
  std::vector<exo::render::JointCurve> curves;
  const char* conditions[] = {"healthy", "pathological", "corrected"};
  const char* joints[] = {"pelvis_tilt",   "hip_flexion_r", "knee_angle_r", "ankle_angle_r",
                          "hip_flexion_l", "knee_angle_l",  "ankle_angle_l"};
  for (const char* j : joints) {
    const int qi = exo::model::find_coordinate_index(spec, j);
    for (int c = 0; c < 3; ++c) {
      exo::render::JointCurve jc{conditions[c], "", j, {}, {}, {}};
      for (int i = 0; i <= 100; ++i) {
        const exo::render::Pose p = synthetic_pose(spec, i / 100.0, knee[c], bias[c]);
        jc.x.push_back(i);
        jc.mean.push_back(p.q[static_cast<std::size_t>(qi)] * 180 / kPi);
        jc.std_dev.push_back(1.0 + 0.5 * c);
      }
      curves.push_back(jc);
    }
  }
  exo::render::FigureOptions fo;
  fo.title = "Synthetic gait (layout check): joint angles over the gait cycle, mean ± std";
  const std::string dir = out_dir.empty() ? "/tmp/exo-bench-render" : out_dir;
  fo.png_path = dir + "/figure2.png";
  fo.svg_path = dir + "/figure2.svg";
  const double fig_ms = best_ms(1, [&] { exo::render::write_joint_angle_figure(curves, fo); });
  std::printf("figure 2 (gnuplot, PNG 1600x800 + SVG): %.0f ms\n", fig_ms);
  /* Training curves from a synthetic log with rl::Trainer's column names. */
  exo::Table log;
  log.columns = {"time/total_timesteps", "rollout/ep_rew_mean", "rollout/ep_len_mean", "disc/loss",
                 "disc/accuracy_expert", "disc/accuracy_policy"};
  for (int i = 1; i <= 200; ++i) {
    log.rows.push_back({4096.0 * i, 300 * (1 - std::exp(-i / 40.0)), 1000,
                        1.4 * std::exp(-i / 60.0) + 0.6, 0.5 + 0.4 * std::exp(-i / 30.0),
                        0.5 - 0.35 * std::exp(-i / 30.0)});
  }
  exo::render::FigureOptions co;
  co.png_path = dir + "/training_curves.png";
  co.svg_path = dir + "/training_curves.svg";
  co.width = 1600;
  co.height = 400;
  const std::string warnings = exo::render::write_training_curves(
      log, "time/total_timesteps", exo::render::default_training_panels(), co);
  std::printf("training curves: gnuplot warnings: %s\n",
              warnings.empty() ? "none" : warnings.c_str());
  exo::io::write_file_atomic(dir + "/filmstrip.png", exo::render::encode_png(strip));
  exo::render::RenderOptions po;
  po.supersample = 2;
  po.camera = exo::render::make_side_camera(exo::render::find_pelvis_origin(spec, pose.q), 1.4, 2.0,
                                            800.0 / 600);
  po.camera.target[1] = 0.9;
  exo::io::write_file_atomic(dir + "/pose.png",
                             exo::render::encode_png(renderer.render(spec, pose, po)));
  std::printf(
      "wrote %s/{filmstrip.png, figure2.png, figure2.svg, pose.png, training_curves.png/.svg}\n",
      dir.c_str());
  return 0;
}
