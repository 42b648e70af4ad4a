// exo-figures: Figure 1 (OSMesa filmstrips of one stride per condition), Figure 2 (gnuplot joint
// angles over the gait cycle, mean ± std over rollouts) and the training curves, from trajectory
// HDF5 files (DESIGN.md layout) and the training CSV log. Prints a JSON summary. Bad input: a
// message naming the file/option, exit 2.
//
//   exo-figures --healthy expert.h5 --pathological patient.h5 --corrected rollouts.h5 --out
//   reports/figs
//               [--training-log log.csv] [--skip-initial 2 (default)] [--frames 8] [--model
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

#include "core/cli.h"
#include "core/error.h"
#include "io/json.h"
#include "io/trajectory.h"
#include "io/yaml.h"
#include "model/model_spec.h"
#include "study/comparison.h"
#include "study/figures.h"

namespace {

using exo::InputError;

constexpr const char* kUsage =
    "exo-figures: Figure 1, Figure 2 and the training curves from any trajectory files (the render stage's figures).\n"
    "usage: exo-figures [--healthy H.h5] [--pathological P.h5] [--corrected C.h5] --out DIR\n"
    "                   [--training-log log.csv] [--skip-initial S] [--frames N] [--group /]\n"
    "                   [--model FILE.yaml]\n";

int run(int argc, char** argv) {
  std::string model_path = std::string(EXO_SOURCE_DIR) + "/data/models/h0914v3.yaml";
  std::string out_dir, log_path, group = "/";
  std::vector<exo::study::FigureCondition> conditions;
  double skip_initial = exo::study::kSkipInitial;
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
  for (exo::study::FigureCondition& cond : conditions) {
    cond.episodes = exo::io::load_trajectories(cond.file, group);
    if (cond.episodes.empty()) throw InputError(cond.file, "no episode_NNN group under " + group);
  }
  exo::study::FigureOptions fo;
  fo.out_dir = out_dir;
  fo.log_path = log_path;
  fo.skip_initial = skip_initial;
  fo.frames = frames;
  std::printf("%s\n", exo::io::to_json(exo::study::make_figures(spec, std::move(conditions), fo), 2).c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return exo::cli::run_main("exo-figures", [&] { return run(argc, argv); });
}
