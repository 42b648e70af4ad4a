// exo-tune: tunes the GH2010 reflex gains of one subject (a `tuning.<run>` section) with src/tune —
// CMA-ES seed, then Ceres — from a .par start point, verifies the result with a longer rollout and
// publishes gains.par and tuning.h5 (gains, objective terms, Ceres summary in the provenance) only
// when the solve is usable and the gait walks (exit 1 otherwise, nothing published).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "core/node.h"
#include "core/rng.h"
#include "gait/closed_loop.h"
#include "gait/walker.h"
#include "pipeline/progress.h"
#include "pipeline/stage.h"
#include "stages/gait_common.h"
#include "tune/tune.h"

namespace {

using namespace exo;

std::string fmt(const char* f, double a, double b = 0, double c = 0, double d = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c, d);
  return buf;
}

/* the stage's one `tuning.<run>` config entry */
std::string tuning_key(const pipeline::StageSpec& s) {
  for (const std::string& c : s.config)
    if (c.rfind("tuning.", 0) == 0) return c;
  throw InputError(s.name + ".config",
                   "exo-tune needs one tuning.<run> section, e.g. tuning.healthy");
}

}  // namespace

int main(int argc, char** argv) {
  return pipeline::run_stage_main(argc, argv, [](pipeline::StageContext& ctx) {
    const std::string key = tuning_key(ctx.spec());
    const Node& t = ctx.section(key);
    const Node& root = ctx.config().root;
    const std::string run = key.substr(7);
    const std::string subject = t.get_string("subject", run);
    const std::string init_name = stages::controller_initial_state(root);

    const model::ModelSpec spec = stages::load_subject_model(root, ctx.config().base_dir, subject);
    const sim::Model model(spec, stages::load_sim_options(root));
    const control::ControllerSpec ctrl = gait::make_controller(model);
    const model::InitialState& init =
        stages::find_init(spec, init_name, "controller.initial_state");

    /* the start: tuning.<run>.start, else the first declared .par input, else controller.params */
    std::string start;
    if (const Node* s = t.find("start"))
      start = stages::config_path(ctx.config().base_dir, s->as_string());
    for (const std::string& in : ctx.spec().inputs)
      if (start.empty() && in.size() > 4 && in.substr(in.size() - 4) == ".par")
        start = ctx.input(in);
    const Node* ctrl_cfg = root.find("controller");
    if (start.empty() && ctrl_cfg && ctrl_cfg->find("params"))
      start = stages::config_path(ctx.config().base_dir, ctrl_cfg->at("params").as_string());
    if (start.empty())
      throw InputError(key + ".start",
                       "no start gains: set start, a .par input or controller.params");
    const control::ReflexGains start_gains = stages::load_gains(ctrl.layout, start);

    tune::TuneOptions o;
    o.rollout.duration = t.get_double("duration", 10);
    o.objective.gait.min_velocity = t.get_double("min_velocity", 1.0);
    o.objective.target_speed = t.get_double("target_speed", 0);
    o.objective.speed_weight = t.get_double("speed_weight", o.objective.speed_weight);
    if (const Node* f = t.find("free")) o.free = f->as_string_vector();
    o.episodes = static_cast<int>(t.get_int("episodes", 1));
    o.offset_std = t.get_double("offset_std", 0.0);
    o.offset_seed = derive_seed(ctx.seed(), "tuning_offsets");
    o.threads = static_cast<int>(t.get_int("threads", 2));
    o.seed = ctx.seed();
    const bool reuse = t.get_bool("reuse", false);
    o.cmaes_evaluations = reuse ? 0 : static_cast<int>(t.get_int("cmaes_evaluations", 0));
    o.cmaes_population = static_cast<int>(t.get_int("cmaes_population", 0));
    o.cmaes_sigma_factor = t.get_double("cmaes_sigma_factor", 1.0);
    o.ceres_iterations = reuse ? 0 : static_cast<int>(t.get_int("ceres_iterations", 0));
    o.relative_step = t.get_double("relative_step", o.relative_step);
    if (auto err = o.validate()) throw InputError(key, *err);

    const double n_free = static_cast<double>(o.free.empty() ? ctrl.layout.size() : o.free.size());
    const double planned = 2 + o.cmaes_evaluations + o.ceres_iterations * (2 * n_free + 2);
    pipeline::Progress progress("exo-tune " + run, planned, "rollouts");
    o.progress = [&](const tune::TuneProgress& p) {
      progress.update(std::min<double>(p.evaluations, planned),
                      p.phase + " iteration " + std::to_string(p.iteration) + ", " +
                          std::to_string(p.evaluations) + " rollouts, best cost " +
                          fmt("%.4g", p.best_cost) + ", speed " + fmt("%.3f m/s", p.best_speed));
    };
    o.stop = [&] { return ctx.stop_requested(); };

    /* CMA-ES works in the run folder (c-cmaes writes actparcmaes.par there; src/sim/cmaes.h) */
    o.work_dir = ctx.dir();
    std::filesystem::create_directories(o.work_dir);
    const tune::TuneResult r = tune::tune_gains(model, ctrl, start_gains, init, o);
    progress.finish("best cost " + fmt("%.4g", r.final.terms.total) + ", speed " +
                    fmt("%.3f m/s", r.final.average_speed));
    ctx.throw_if_stopped();

    /* verification: the published gains must walk verify_duration without falling, from the
       start and from each perturbed start of the objective (the first failure is reported) */
    gait::RolloutOptions vo;
    vo.duration = t.get_double("verify_duration", 20);
    gait::RolloutResult v = gait::rollout(model, ctrl, r.gains, init, vo);
    int v_episode = 0;
    for (int k = 1; k < o.episodes && !v.failed(); ++k) {
      gait::RolloutOptions vk = vo;
      vk.extra_offsets = gait::draw_offsets(o.offset_seed + k, o.offset_std);
      gait::RolloutResult rk = gait::rollout(model, ctrl, r.gains, init, vk);
      if (rk.failed()) v = std::move(rk), v_episode = k;
    }
    const double v_speed = gait::compute_average_speed(v.trajectory, 2.0);
    const double target = o.objective.target_speed, tol = t.get_double("speed_tolerance", 0);
    ctx.add_figure("initial_cost", r.initial.terms.total);
    ctx.add_figure("initial_speed", r.initial.average_speed);
    ctx.add_figure("cmaes_cost", r.after_cmaes.terms.total);
    ctx.add_figure("final_cost", r.final.terms.total);
    ctx.add_figure("evaluations", static_cast<double>(r.evaluations));
    ctx.add_figure("ceres_iterations", static_cast<double>(r.ceres_iterations));
    ctx.add_figure("verify_time", v.end_time);
    ctx.add_figure("verify_speed", v_speed);
    ctx.add_figure("verify_fell", v.failed() ? "true" : "false");
    if (!r.ceres_usable) throw std::runtime_error("Ceres solution unusable: " + r.ceres_brief);
    if (v.failed())
      throw std::runtime_error(
          std::string("tuned gains do not walk: ") + sim::to_string(v.status) +
          " at t = " + fmt("%.3f s", v.end_time) + " of " + fmt("%.1f s", vo.duration) +
          (v_episode > 0 ? " from perturbed start " + std::to_string(v_episode) : std::string()));
    if (target > 0 && tol > 0 && std::abs(v_speed - target) > tol)
      throw std::runtime_error("speed " + fmt("%.3f", v_speed) + " m/s outside " +
                               fmt("%.2f ± %.2f", target, tol));

    stages::save_gains(ctrl.layout, r.gains, ctx.output("gains.par"));
    io::Provenance prov = ctx.provenance();
    io::H5Writer w(ctx.output("tuning.h5"));
    w.set_provenance(prov);
    w.write_vector("/gains", r.gains.values, "1");
    std::vector<std::string> names;
    for (const auto& p : ctrl.layout.params) names.push_back(p.name);
    std::string joined;
    for (const std::string& n : names) joined += (joined.empty() ? "" : " ") + n;
    w.set_attribute("/gains", "names", joined);
    const gait::ObjectiveTerms& m = r.final.terms;
    w.write_vector("/objective", {m.gait, m.effort, m.ankle, m.knee, m.grf, m.speed, m.total}, "1");
    w.set_attribute("/objective", "columns", "gait effort ankle knee grf speed total");
    w.set_attribute("/", "ceres_summary",
                    r.ceres_ran ? r.ceres_report : std::string("Ceres not run"));
    w.set_attribute("/", "ceres_brief", r.ceres_brief);
    w.set_attribute("/", "start_gains", start);
    w.set_attribute("/", "reused_unchanged", static_cast<std::int64_t>(reuse ? 1 : 0));
    w.set_attribute("/", "verify_speed", v_speed);
    w.set_attribute("/", "verify_duration", v.end_time);
    stages::write_episode(w, "/verification", v.trajectory, 0, v.failed(), v.end_time);
    w.commit();
    ctx.set_summary_line(run + ": cost " +
                         fmt("%.4g → %.4g", r.initial.terms.total, r.final.terms.total) +
                         ", walks " + fmt("%.1f s at %.3f m/s", v.end_time, v_speed) + ", " +
                         std::to_string(r.evaluations) + " rollouts");
  });
}
