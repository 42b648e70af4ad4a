// exo-walk: the closed reflex loop (src/gait) of a subject of pipeline.yaml with the GH2010 gains
// of a .par file; prints a JSON summary (simulated time, average speed, fell, status, distance, the
// SCONE measures). Bad input: a message naming the file/key, exit 2.
//
//   exo-walk --subject healthy --params data/params/healthy_tuned.par --seconds 20
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "gait/closed_loop.h"
#include "gait/measures.h"
#include "pipeline/config.h"
#include "sim/sim.h"
#include "stages/gait_common.h"

namespace {

constexpr const char* kUsage =
    "usage: exo-walk [--config pipeline.yaml] [--profile P] [--subject healthy|patient] [--params "
    "FILE.par]\n"
    "                [--seconds T] [--initial-state NAME] [--min-velocity V] [--target-speed V]\n"
    "                [--compare-subject S --compare-params FILE.par]   (hip/knee cycle RMSE vs "
    "that gait)\n";

double parse_number(const std::string& key, const std::string& text) {
  double v = 0;
  auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() ||
      !std::isfinite(v))
    throw exo::InputError(key, "expected a number, got \"" + text + "\"");
  return v;
}

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace exo;
  try {
    std::string config = "pipeline.yaml", profile, subject = "healthy",
                params = "data/params/gh2010_init.par";
    std::string init = "InitStateH0918Gait10ActA", compare_subject, compare_params;
    double seconds = 20, min_velocity = 1.0, target_speed = 1.2;
    for (int i = 1; i < argc; ++i) {
      const std::string k = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw InputError(k, "expected a value");
        return argv[++i];
      };
      if (k == "--config")
        config = value();
      else if (k == "--profile")
        profile = value();
      else if (k == "--subject")
        subject = value();
      else if (k == "--params")
        params = value();
      else if (k == "--seconds")
        seconds = parse_number(k, value());
      else if (k == "--initial-state")
        init = value();
      else if (k == "--min-velocity")
        min_velocity = parse_number(k, value());
      else if (k == "--target-speed")
        target_speed = parse_number(k, value());
      else if (k == "--compare-subject")
        compare_subject = value();
      else if (k == "--compare-params")
        compare_params = value();
      else if (k == "--help" || k == "-h") {
        std::fputs(kUsage, stdout);
        return 0;
      } else
        throw InputError(k, "unknown option");
    }
    if (!(seconds > 0)) throw InputError("--seconds", "expected a positive duration");
    pipeline::LoadOptions lo;
    lo.config_file = config;
    lo.profile = profile;
    const pipeline::PipelineConfig cfg = pipeline::load_pipeline_config(lo);
    const model::ModelSpec spec = stages::load_subject_model(cfg.root, cfg.base_dir, subject);
    const sim::Model model(spec, stages::load_sim_options(cfg.root));
    const control::ControllerSpec ctrl = gait::make_controller(model);
    const control::ReflexGains gains = stages::load_gains(ctrl.layout, params);
    gait::RolloutOptions ro;
    ro.duration = seconds;
    const auto t0 = std::chrono::steady_clock::now();
    const gait::RolloutResult r =
        gait::rollout(model, ctrl, gains, stages::find_init(spec, init, "--initial-state"), ro);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    gait::ObjectiveOptions oo;
    oo.max_duration = seconds;
    oo.gait.min_velocity = min_velocity;
    oo.target_speed = target_speed;
    const gait::ObjectiveTerms m =
        gait::compute_objective(r.trajectory, model.total_mass(), model.body_weight(), oo);
    const gait::GaitMeasureResult gm =
        gait::compute_gait_measure(r.trajectory, model.body_weight(), seconds, oo.gait);
    /* optional comparison: mean right-leg cycle of hip and knee (from 2 s on) vs another
     * subject/gains */
    std::string compare;
    if (!compare_subject.empty() || !compare_params.empty()) {
      if (compare_subject.empty() || compare_params.empty())
        throw InputError("--compare-subject", "needs --compare-params too (and vice versa)");
      const model::ModelSpec cspec =
          stages::load_subject_model(cfg.root, cfg.base_dir, compare_subject);
      const sim::Model cmodel(cspec, stages::load_sim_options(cfg.root));
      const control::ControllerSpec cctrl = gait::make_controller(cmodel);
      const gait::RolloutResult c =
          gait::rollout(cmodel, cctrl, stages::load_gains(cctrl.layout, compare_params),
                        stages::find_init(cspec, init, "--initial-state"), ro);
      compare = ", \"compare\": {\"subject\": \"" + compare_subject +
                "\", \"fell\": " + (c.failed() ? "true" : "false");
      for (const char* col : {"hip_flexion_r", "knee_angle_r", "ankle_angle_r"}) {
        const auto a = gait::compute_mean_cycle(r.trajectory, col, model.body_weight());
        const auto b = gait::compute_mean_cycle(c.trajectory, col, cmodel.body_weight());
        const double rmse = a.empty() || b.empty() ? NAN : gait::compute_rmse(a, b) * 180 / M_PI;
        compare += std::string(", \"") + col + "_cycle_rmse_deg\": " + num(rmse);
      }
      compare += "}";
    }
    std::printf(
        "{\"subject\": \"%s\", \"params\": \"%s\", \"simulated_time\": %s, \"average_speed\": %s, "
        "\"fell\": %s, "
        "\"status\": \"%s\", \"distance\": %s, \"steps\": %d, \"speed_after_2s\": %s, "
        "\"cost_of_transport\": %s, "
        "\"objective\": {\"total\": %s, \"gait\": %s, \"effort\": %s, \"ankle\": %s, \"knee\": %s, "
        "\"grf\": %s, "
        "\"speed\": %s}, \"wall_s\": %s%s}\n",
        subject.c_str(), params.c_str(), num(r.end_time).c_str(), num(r.average_speed()).c_str(),
        r.failed() ? "true" : "false", sim::to_string(r.status),
        num(r.final_com_x - r.initial_com_x).c_str(), gm.steps, num(m.average_speed).c_str(),
        num(m.cost_of_transport).c_str(), num(m.total).c_str(), num(m.gait).c_str(),
        num(m.effort).c_str(), num(m.ankle).c_str(), num(m.knee).c_str(), num(m.grf).c_str(),
        num(m.speed).c_str(), num(wall).c_str(), compare.c_str());
    return 0;
  } catch (const InputError& e) {
    std::fprintf(stderr, "exo-walk: %s\n%s", e.what(), kUsage);
    return 2;
  }
}
