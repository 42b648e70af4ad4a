// exo-train: GAIL + PPO on the exoskeleton environment (src/env) with the expert observations of the `expert`
// stage. The `training` section gives the trainer (rl/config.h), the env options, the subject and its gains, the
// named reward configuration (gail | gail_task) and the checkpoint interval. Environments are stepped on all
// cores (env_threads 0 = hardware threads).
//
// Interruption and resume: every checkpoint_every iterations the complete trainer snapshot is saved atomically to
// <stage dir>/work/checkpoint.ckpt beside <stage dir>/work/log.csv; a rerun whose config and inputs hash the same
// (the key stored in the checkpoint) continues from it (log rows after the checkpoint are dropped). ExoEnv cannot
// snapshot a Simbody state, so the episodes in progress at the checkpoint are restarted (rl::VecEnv::restore);
// everything else — networks, optimisers, normalisers, RNG streams, step counts — continues exactly. SIGINT /
// SIGTERM save a checkpoint before exiting. The declared outputs (policy .ckpt and log.csv) are published only at
// the end, atomically; work/ is then removed, so a forced rerun of a finished stage trains afresh.
#include <cstdio>
#include <filesystem>

#include "io/atomic_file.h"
#include "io/checkpoint.h"
#include "io/csv_log.h"
#include "pipeline/progress.h"
#include "pipeline/stage.h"
#include "stages/env_common.h"

namespace {

using namespace exo;
namespace fs = std::filesystem;

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string find_output(const pipeline::StageSpec& s, const std::string& ext) {
  for (const std::string& o : s.outputs)
    if (ends_with(o, ext)) return o;
  throw InputError(s.name + ".outputs", "exo-train writes one " + ext + " output");
}

/* what must match for a resume: the stage's resolved config and its inputs */
std::string resume_key(const io::Provenance& p) {
  std::string k = p.config_hash;
  for (const auto& [path, hash] : p.input_hashes) k += "\n" + hash;
  return k;
}

}  // namespace

int main(int argc, char** argv) {
  return pipeline::run_stage_main(argc, argv, [](pipeline::StageContext& ctx) {
    const Node& root = ctx.config().root;
    const stages::TrainingConfig cfg = stages::make_training_config(ctx.section("training"), ctx.seed());
    const std::string gains_file = ctx.input(cfg.gains), expert_file = ctx.input(cfg.expert);
    const std::unique_ptr<stages::Walking> walking =
        stages::load_walking(root, ctx.config().base_dir, cfg.subject, gains_file);
    const rl::ExpertData expert =
        stages::make_expert_data(io::load_trajectories(expert_file), cfg.env.policy_period, expert_file);

    rl::VecEnv venv(stages::make_envs(*walking, cfg.env, cfg.envs), derive_seed(cfg.seed, "envs"),
                    cfg.env_threads);
    rl::Trainer trainer(cfg.trainer, venv, &expert);

    const std::string work = ctx.dir() + "/work";
    fs::create_directories(work);
    const std::string ckpt = work + "/checkpoint.ckpt", csv = work + "/log.csv";
    const std::string key = resume_key(ctx.provenance());
    bool resumed = false;
    if (fs::exists(ckpt) && fs::exists(csv)) {
      io::CheckpointData d = io::load_checkpoint(ckpt);
      auto it = d.texts.find("stage/resume_key");
      if (it != d.texts.end() && it->second == key) {
        d.texts.erase(it);
        trainer.restore({d.arrays, d.texts});
        resumed = true;
      }
    }
    io::CsvLog log = resumed ? io::CsvLog::resume(csv, trainer.log_columns(), trainer.iteration())
                             : io::CsvLog::create(csv, trainer.log_columns());
    auto save = [&] {
      rl::Snapshot s = trainer.snapshot();
      s.texts["stage/resume_key"] = key;
      io::save_checkpoint(ckpt, {s.arrays, s.texts});
    };
    if (resumed)
      std::fprintf(stderr, "exo-train: resuming at iteration %lld (%lld steps)\n",
                   static_cast<long long>(trainer.iteration()), static_cast<long long>(trainer.steps()));

    pipeline::Progress progress("exo-train", static_cast<double>(cfg.trainer.total_steps), "steps");
    double last_rew = 0, last_len = 0, fps = 0;
    trainer.train([&](const rl::Progress& p, const rl::LogRow& row) {
      log.append(row.values);
      last_rew = row.at("rollout/ep_rew_mean");
      last_len = row.at("rollout/ep_len_mean");
      fps = p.steps_per_s;
      char extra[160];
      std::snprintf(extra, sizeof extra, "it %lld, %.0f steps/s, ep_len_mean %.0f, ep_rew_mean %.2f",
                    static_cast<long long>(p.iteration), p.steps_per_s, last_len, last_rew);
      progress.update(static_cast<double>(p.steps), extra);
      if (cfg.checkpoint_every > 0 && p.iteration % cfg.checkpoint_every == 0) save();
      return !ctx.stop_requested();
    });
    save();
    ctx.throw_if_stopped();

    long failures = 0;
    for (int e = 0; e < venv.size(); ++e) failures += static_cast<env::ExoEnv&>(venv.env(e)).failures();
    rl::Snapshot s = trainer.snapshot();
    io::save_checkpoint(ctx.output(find_output(ctx.spec(), ".ckpt")), {s.arrays, s.texts});
    io::write_file_atomic(ctx.output(find_output(ctx.spec(), ".csv")), io::read_file(csv));
    /* published: the resume point has served (a forced rerun trains afresh, deterministically) */
    fs::remove_all(work);
    progress.finish();
    ctx.add_figure("steps", static_cast<double>(trainer.steps()));
    ctx.add_figure("iterations", static_cast<double>(trainer.iteration()));
    ctx.add_figure("steps_per_s", fps);
    ctx.add_figure("ep_rew_mean", last_rew);
    ctx.add_figure("ep_len_mean", last_len);
    ctx.add_figure("sim_failures_since_start", static_cast<double>(failures));
    ctx.add_figure("resumed", resumed ? 1.0 : 0.0);
    char line[200];
    std::snprintf(line, sizeof line, "%lld steps (%s), %.0f steps/s, ep_len_mean %.0f, ep_rew_mean %.3f",
                  static_cast<long long>(trainer.steps()), cfg.reward.c_str(), fps, last_len, last_rew);
    ctx.set_summary_line(line);
  });
}
