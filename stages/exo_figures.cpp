// exo-figures: Figure 1 (OSMesa filmstrips of one stride per condition), Figure 2 (gnuplot joint
// angles over the gait cycle, mean ± std over rollouts) and the training curves, from trajectory
// HDF5 files (DESIGN.md layout) and the training CSV log. Prints a JSON summary. Bad input: a
// message naming the file/option, exit 2.
//
//   exo-figures --healthy expert.h5 --pathological patient.h5 --corrected rollouts.h5 --out
//   reports/figs
//               [--training-log log.csv] [--skip-initial 2] [--frames 8] [--model
//               data/models/h0914v3.yaml]
//
// Definitions: strides come from metrics::compute_gait_events on the vertical GRF (thresholds of
// metrics::GaitEventOptions, body weight = model mass × |gravity|), ignoring the first
// --skip-initial seconds. Figure 1 shows the first right stride of each condition's first episode,
// --frames poses from right heel strike on. Figure 2 shows metrics::compute_cycle_profile (per
// rollout the mean over its strides, then mean ± sample SD over rollouts), pelvis tilt and
// right-leg angles over right strides, left-leg angles over left strides, in degrees.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cli.h"
#include "core/error.h"
#include "io/atomic_file.h"
#include "io/csv_log.h"
#include "io/trajectory.h"
#include "io/yaml.h"
#include "metrics/gait.h"
#include "model/model_spec.h"
#include "render/filmstrip.h"
#include "render/plots.h"
#include "render/png.h"

namespace {

using exo::InputError;

constexpr const char* kUsage =
    "usage: exo-figures [--healthy H.h5] [--pathological P.h5] [--corrected C.h5] --out DIR\n"
    "                   [--training-log log.csv] [--skip-initial S] [--frames N] [--group /]\n"
    "                   [--model FILE.yaml]\n";
constexpr double kPi = 3.14159265358979323846;

struct Condition {
  std::string name;
  std::string file;
  std::vector<exo::Trajectory> episodes;
};

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  return out + "\"";
}

int run(int argc, char** argv) {
  std::string model_path = std::string(EXO_SOURCE_DIR) + "/data/models/h0914v3.yaml";
  std::string out_dir, log_path, group = "/";
  std::vector<Condition> conditions;
  double skip_initial = 1.0;
  int frames = 8;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw InputError(a, "expected a value");
      return argv[++i];
    };
    if (a == "--healthy" || a == "--pathological" || a == "--corrected") {
      conditions.push_back({a.substr(2), value(), {}});
    } else if (a == "--out") {
      out_dir = value();
    } else if (a == "--training-log") {
      log_path = value();
    } else if (a == "--skip-initial") {
      skip_initial = exo::cli::parse_number(a, value());
    } else if (a == "--frames") {
      frames = exo::cli::parse_int(a, value());
    } else if (a == "--group") {
      group = value();
    } else if (a == "--model") {
      model_path = value();
    } else if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else {
      throw InputError(a, std::string("unknown option\n") + kUsage);
    }
  }
  if (out_dir.empty())
    throw InputError("--out", std::string("expected an output folder\n") + kUsage);
  if (conditions.empty() && log_path.empty())
    throw InputError("exo-figures",
                     std::string("expected a condition or a training log\n") + kUsage);
  if (frames < 1 || frames > 32) throw InputError("--frames", "expected 1..32");

  const exo::model::ModelSpec spec =
      exo::model::make_model_spec(exo::io::load_yaml_file(model_path));
  exo::metrics::GaitOptions gait;
  gait.body_mass = exo::model::total_mass(spec);
  gait.gravity = std::abs(spec.gravity[1]);
  gait.skip_initial = skip_initial;
  exo::io::make_dirs(out_dir);
  std::string json = "{\"out\": " + json_string(out_dir) + ", \"conditions\": [";

  if (!conditions.empty()) {
    std::vector<exo::render::FilmstripRow> rows;
    std::vector<exo::render::JointCurve> curves;
    const std::vector<std::pair<std::string, std::vector<std::string>>> legs = {
        {"r", {"pelvis_tilt", "hip_flexion_r", "knee_angle_r", "ankle_angle_r"}},
        {"l", {"hip_flexion_l", "knee_angle_l", "ankle_angle_l"}}};
    for (std::size_t c = 0; c < conditions.size(); ++c) {
      Condition& cond = conditions[c];
      cond.episodes = exo::io::load_trajectories(cond.file, group);
      if (cond.episodes.empty()) throw InputError(cond.file, "no episode_NNN group under " + group);
      /* Figure 1: the first right stride of the first episode. */
      const exo::Trajectory& first = cond.episodes.front();
      const exo::metrics::GaitEvents events = exo::metrics::compute_gait_events(
          first, gait.body_mass * gait.gravity, gait.events, first.time[0] + skip_initial);
      if (events.strides_r.empty()) {
        throw InputError(cond.file, "episode_000 has no right stride after " +
                                        std::to_string(skip_initial) +
                                        " s (see metrics::GaitEventOptions)");
      }
      const exo::metrics::Stride stride = events.strides_r.front();
      exo::render::FilmstripRow row;
      row.label = std::string("(") + static_cast<char>('a' + c) + ") " + cond.name;
      row.frames = exo::render::sample_stride(exo::render::make_pose_series(spec, first),
                                              stride.start, stride.end, frames);
      rows.push_back(std::move(row));
      /* Figure 2: mean ± SD over rollouts of each rollout's mean cycle, in degrees. */
      int rollouts = 0;
      for (const auto& [leg, names] : legs) {
        std::vector<exo::metrics::Feature> features;
        for (const std::string& n : names) features.push_back({"q", n});
        const exo::metrics::CycleProfile prof =
            exo::metrics::compute_cycle_profile(cond.episodes, features, leg, gait);
        if (prof.rollouts == 0)
          throw InputError(cond.file, "no stride of leg " + leg + " in any episode");
        rollouts = prof.rollouts;
        for (std::size_t f = 0; f < names.size(); ++f) {
          exo::render::JointCurve jc{cond.name, "", names[f], {}, {}, {}};
          for (Eigen::Index k = 0; k < prof.percent.size(); ++k) {
            jc.x.push_back(prof.percent[k]);
            jc.mean.push_back(prof.mean(k, static_cast<Eigen::Index>(f)) * 180 / kPi);
            jc.std_dev.push_back(prof.sd(k, static_cast<Eigen::Index>(f)) * 180 / kPi);
          }
          curves.push_back(std::move(jc));
        }
      }
      json += std::string(c ? ", " : "") + "{\"name\": " + json_string(cond.name) +
              ", \"episodes\": " + std::to_string(cond.episodes.size()) +
              ", \"rollouts_with_strides\": " + std::to_string(rollouts) +
              ", \"filmstrip_stride\": [" + std::to_string(stride.start) + ", " +
              std::to_string(stride.end) + "]}";
    }
    /* Panels ordered pelvis, right leg, left leg (first-seen order of the curves' joints). */
    exo::render::Renderer renderer;
    exo::render::FilmstripOptions film;
    film.frame_captions = exo::render::stride_captions(frames);
    const exo::render::Image strip = exo::render::render_filmstrip(renderer, spec, rows, film);
    exo::io::write_file_atomic(out_dir + "/figure1.png", exo::render::encode_png(strip));
    exo::render::FigureOptions fo;
    fo.png_path = out_dir + "/figure2.png";
    fo.svg_path = out_dir + "/figure2.svg";
    fo.title = "Joint angles over the gait cycle (mean ± SD over rollouts)";
    exo::render::write_joint_angle_figure(curves, fo);
  }
  json += "]";
  if (!log_path.empty()) {
    const exo::io::CsvTable log = exo::io::read_csv_log(log_path);
    const auto panels =
        exo::render::find_available_panels(log, exo::render::default_training_panels());
    if (panels.empty())
      throw InputError(log_path, "none of the default training columns has a value");
    exo::render::FigureOptions co;
    co.png_path = out_dir + "/training_curves.png";
    co.svg_path = out_dir + "/training_curves.svg";
    co.height = 400;
    exo::render::write_training_curves(log, "time/total_timesteps", panels, co);
    json += ", \"training_panels\": " + std::to_string(panels.size());
  }
  std::printf("%s}\n", json.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return exo::cli::run_main("exo-figures", [&] { return run(argc, argv); });
}
