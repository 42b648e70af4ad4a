// exo-evaluate: the paper's comparison of three conditions, `episodes` rollouts each with the same seeds for
// every condition, into rollouts.h5 (study/evaluation.h defines the conditions, the seeds and the layout). Key
// figures: per condition falls, mean speed and duration; the distances from the healthy gait are the metrics
// stage's job alone.
#include <cstdio>

#include "io/checkpoint.h"
#include "pipeline/stage.h"
#include "study/evaluation.h"

int main(int argc, char** argv) {
  using namespace exo;
  return pipeline::run_stage_main(argc, argv, [](pipeline::StageContext& ctx) {
    const Node& root = ctx.config().root;
    const Node& ev = ctx.section("evaluation");
    const study::EvaluationOptions o = study::make_evaluation_options(ev);
    const env::ExoEnvOptions eo = study::make_evaluation_env_options(ctx.section("training.env"), o, ev);
    const std::unique_ptr<study::Subject> healthy =
        study::load_subject(root, ctx.config().base_dir, o.healthy_subject, ctx.input(o.healthy_gains));
    const std::unique_ptr<study::Subject> patient =
        study::load_subject(root, ctx.config().base_dir, o.patient_subject, ctx.input(o.patient_gains));
    const std::string policy_file = ctx.input(o.policy);
    const io::CheckpointData ck = io::load_checkpoint(policy_file);
    const rl::SnapshotPolicy policy(rl::Snapshot{ck.arrays, ck.texts}, policy_file);
    std::string h5 = ctx.output_with_extension(".h5");
    if (h5.empty()) h5 = ctx.output("rollouts.h5");
    const std::vector<study::ConditionSummary> summary = study::run_evaluation(
        *healthy, *patient, policy, eo, o.episodes, ctx.seed(), h5, ctx.provenance(), ctx.stop_callback());
    std::string line;
    for (const study::ConditionSummary& c : summary) {
      ctx.add_figure(c.name + "_falls", static_cast<double>(c.falls));
      ctx.add_figure(c.name + "_mean_speed", c.mean_speed);
      ctx.add_figure(c.name + "_mean_duration", c.mean_duration);
      char buf[160];
      std::snprintf(buf, sizeof buf, "%s%s %d/%d fell, %.2f s, %.3f m/s", line.empty() ? "" : "; ", c.name.c_str(),
                    c.falls, o.episodes, c.mean_duration, c.mean_speed);
      line += buf;
    }
    ctx.set_summary_line(line);
  });
}
