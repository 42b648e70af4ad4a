// exo-train: GAIL + PPO on the exoskeleton environment (src/env) with the expert observations of the `expert`
// stage (study::train_policy). The `training` section gives the trainer (rl/config.h), the env options, the
// subject and its gains, the named reward configuration (gail | gail_task, or sweep_best: the sweep stage's selected weights) and the checkpoint interval.
// Environments are stepped on all cores (env_threads 0 = hardware threads). Resumable: a rerun with the same
// config and inputs continues from <stage dir>/work/ (study/training.h); SIGINT/SIGTERM save a checkpoint first.
#include <cstdio>

#include "io/json.h"
#include "io/trajectory.h"
#include "pipeline/stage.h"
#include "study/episodes.h"
#include "study/sweep.h"
#include "study/training.h"

int main(int argc, char** argv) {
  using namespace exo;
  return pipeline::run_stage_main(argc, argv, [](pipeline::StageContext& ctx) {
    const Node& t = ctx.section("training");
    /* training.reward: sweep_best takes the sweep stage's selection (training.selection: sweep/selected.json) */
    Node best;
    if (t.get_string("reward", "") == study::kSweepBest) {
      const std::string file = ctx.input(t.at("selection").as_string());
      best = study::selected_weights(io::load_json_file(file), file);
    }
    const study::TrainingConfig cfg =
        study::make_training_config(t, ctx.seed(), best.is_map() ? &best : nullptr);
    const std::string gains_file = ctx.input(cfg.gains), expert_file = ctx.input(cfg.expert);
    const std::unique_ptr<study::Subject> subject =
        study::load_subject(ctx.config().root, ctx.config().base_dir, cfg.subject, gains_file);
    const rl::ExpertData expert =
        study::make_expert_data(io::load_trajectories(expert_file), cfg.env.policy_period, expert_file);
    study::TrainingFiles files;
    files.work_dir = ctx.dir() + "/work";
    /* the policy: the .ckpt output that is not snapshots.ckpt (optional: the policy at training.snapshot_steps) */
    for (const std::string& o : ctx.spec().outputs) {
      if (o == "snapshots.ckpt") files.snapshots = ctx.output(o);
      else if (files.policy.empty() && o.ends_with(".ckpt")) files.policy = ctx.output(o);
    }
    files.log = ctx.output_with_extension(".csv");
    if (files.policy.empty() || files.log.empty())
      throw InputError("stages." + ctx.spec().name + ".outputs", "exo-train writes one .ckpt and one .csv output");
    /* what must match for a resume: the stage's resolved config and its inputs */
    files.iteration_limit = ctx.iteration_limit();
    files.resume_key = ctx.provenance().config_hash;
    for (const auto& [path, hash] : ctx.provenance().input_hashes) files.resume_key += "\n" + hash;
    if (files.iteration_limit > 0) files.resume_key += "\nstop after " + std::to_string(files.iteration_limit);
    const study::TrainingSummary s = study::train_policy(cfg, *subject, expert, files, ctx.stop_callback());
    ctx.add_figure("steps", static_cast<double>(s.steps));
    ctx.add_figure("iterations", static_cast<double>(s.iterations));
    ctx.add_figure("steps_per_s", s.steps_per_s);
    ctx.add_figure("ep_rew_mean", s.ep_rew_mean);
    ctx.add_figure("ep_len_mean", s.ep_len_mean);
    ctx.add_figure("sim_failures_since_start", static_cast<double>(s.sim_failures));
    ctx.add_figure("resumed", s.resumed ? 1.0 : 0.0);
    char line[200];
    std::snprintf(line, sizeof line, "%lld steps (%s), %.0f steps/s, ep_len_mean %.0f, ep_rew_mean %.3f", s.steps,
                  cfg.reward.c_str(), s.steps_per_s, s.ep_len_mean, s.ep_rew_mean);
    ctx.set_summary_line(line);
  });
}
