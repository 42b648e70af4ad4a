// Figure 1 (OSMesa filmstrips of one stride per condition), Figure 2 (gnuplot joint angles over the gait cycle,
// mean ± SD over rollouts) and the training curves: shared by the exo-figures tool and the render stage.
//
// Definitions: strides come from metrics::compute_gait_events on the vertical GRF (thresholds of
// metrics::GaitEventOptions, body weight = model mass × |gravity|), ignoring the first skip_initial seconds.
// Figure 1 shows the first right stride of each condition's first episode, `frames` poses from right heel strike
// on. Figure 2 shows metrics::compute_cycle_profile (per rollout the mean over its strides, then mean ± sample SD
// over rollouts), pelvis tilt and right-leg angles over right strides, left-leg angles over left strides, in
// degrees.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/trajectory.h"
#include "io/atomic_file.h"
#include "io/csv_log.h"
#include "metrics/gait.h"
#include "model/model_spec.h"
#include "render/filmstrip.h"
#include "render/plots.h"
#include "render/png.h"

namespace exo::stages {

/// One condition's episodes (`file` names them in messages).
struct FigureCondition {
  std::string name;
  std::string file;
  std::vector<exo::Trajectory> episodes;
};

/// Where the figures go and how they are made.
struct FigureOptions {
  std::string out_dir;           ///< figure1.png, figure2.{png,svg}, training_curves.{png,svg}.
  std::string log_path;          ///< training CSV log; empty: no training curves.
  double skip_initial = 1.0;     ///< [s]
  int frames = 8;                ///< filmstrip frames per stride.
};

inline std::string figures_json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  return out + "\"";
}

/// Makes the figures; returns a JSON summary. Throws InputError naming the file for unusable input.
inline std::string make_figures(const exo::model::ModelSpec& spec, std::vector<FigureCondition> conditions,
                                const FigureOptions& options) {
  using exo::InputError;
  constexpr double kPi = 3.14159265358979323846;
  const std::string& out_dir = options.out_dir;
  const std::string& log_path = options.log_path;
  const double skip_initial = options.skip_initial;
  const int frames = options.frames;
  exo::metrics::GaitOptions gait;
  gait.body_mass = exo::model::total_mass(spec);
  gait.gravity = std::abs(spec.gravity[1]);
  gait.skip_initial = skip_initial;
  exo::io::make_dirs(out_dir);
  std::string json = "{\"out\": " + figures_json_string(out_dir) + ", \"conditions\": [";

  std::string skipped;
  if (!conditions.empty()) {
    std::vector<exo::render::FilmstripRow> rows;
    std::vector<exo::render::JointCurve> curves;
    const std::vector<std::pair<std::string, std::vector<std::string>>> legs = {
        {"r", {"pelvis_tilt", "hip_flexion_r", "knee_angle_r", "ankle_angle_r"}},
        {"l", {"hip_flexion_l", "knee_angle_l", "ankle_angle_l"}}};
    for (std::size_t c = 0; c < conditions.size(); ++c) {
      FigureCondition& cond = conditions[c];
      if (cond.episodes.empty()) throw InputError(cond.file, "no episodes of condition " + cond.name);
      /* Figure 1: the first right stride of the first episode. */
      const exo::Trajectory& first = cond.episodes.front();
      const exo::metrics::GaitEvents events = exo::metrics::compute_gait_events(
          first, gait.body_mass * gait.gravity, gait.events, first.time[0] + skip_initial);
      if (events.strides_r.empty()) {
        /* a condition without a stride (a gait that falls early) is left out of both figures and reported */
        skipped += std::string(skipped.empty() ? "" : ", ") + figures_json_string(cond.name);
        continue;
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
        if (prof.rollouts == 0) continue; /* no stride of this leg in any episode */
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
      json += std::string(rows.size() > 1 ? ", " : "") + "{\"name\": " + figures_json_string(cond.name) +
              ", \"episodes\": " + std::to_string(cond.episodes.size()) +
              ", \"rollouts_with_strides\": " + std::to_string(rollouts) +
              ", \"filmstrip_stride\": [" + std::to_string(stride.start) + ", " +
              std::to_string(stride.end) + "]}";
    }
    if (rows.empty()) {
      throw InputError(conditions.front().file, "no right stride in any condition after " +
                                                    std::to_string(skip_initial) +
                                                    " s (see metrics::GaitEventOptions)");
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
  json += "], \"skipped\": [" + skipped + "]";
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
  return json + "}";
}

}  // namespace exo::stages
