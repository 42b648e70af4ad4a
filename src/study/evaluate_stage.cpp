// exo-evaluate's check and run (study/stages.h).
#include <cstdio>
#include <optional>

#include "core/field_io.h"
#include "io/checkpoint.h"
#include "rl/trainer.h"
#include "study/evaluation.h"
#include "study/stages.h"
#include "study/subject.h"

namespace exo::study {

EvaluationOptions check_evaluation_rollouts(ConfigCheck& c, const stage::Declaration& s, bool drives) {
  const Node& ev = s.section(c.root(), "evaluation");
  const EvaluationOptions o = make_evaluation_options(ev);
  const Node& env_node = s.section(c.root(), "training.env");
  c.check_policy_period(env_node, make_evaluation_env_options(env_node, o, ev));
  c.check_initial_state(c.named_subject(ev, "healthy_subject", o.healthy_subject));
  (void)c.named_subject(ev, "patient_subject", o.patient_subject);
  ConfigCheck::require_input(s, field_or_section(ev, o, o.healthy_gains), o.healthy_gains);
  ConfigCheck::require_input(s, field_or_section(ev, o, o.patient_gains), o.patient_gains);
  if (drives) {
    ConfigCheck::require_input(s, field_or_section(ev, o, o.policy), o.policy);
    if (!o.pd_tracking.empty()) ConfigCheck::require_input(s, field_or_section(ev, o, o.pd_tracking), o.pd_tracking);
  }
  return o;
}

void check_evaluate(ConfigCheck& c, const stage::Declaration& s) {
  (void)check_evaluation_rollouts(c, s, true);
  ConfigCheck::require_output(s, "one .h5 output (rollouts.h5)", ConfigCheck::has_output_ending(s, ".h5"));
}

void run_evaluate(stage::View& v) {
  const Node& root = v.root();
  const Node& ev = v.section("evaluation");
  const EvaluationOptions o = make_evaluation_options(ev);
  const env::ExoEnvOptions eo = make_evaluation_env_options(v.section("training.env"), o, ev);
  const std::unique_ptr<Subject> healthy =
      load_subject(root, v.base_dir(), o.healthy_subject, v.input(o.healthy_gains));
  const std::unique_ptr<Subject> patient =
      load_subject(root, v.base_dir(), o.patient_subject, v.input(o.patient_gains));
  const std::string policy_file = v.input(o.policy);
  const io::CheckpointData ck = io::load_checkpoint(policy_file);
  const rl::SnapshotPolicy policy(rl::Snapshot{ck.arrays, ck.texts}, policy_file);
  std::string h5 = v.output_with_extension(".h5");
  if (h5.empty()) h5 = v.output("rollouts.h5");
  std::optional<PdTracking> pd;
  if (!o.pd_tracking.empty()) {
    const std::string file = v.input(o.pd_tracking);
    pd = load_pd_tracking(file);
    check_unseen_by_tuning(*pd, o.episodes, v.seed(), file);
  }
  const Drives drives{&policy, pd ? &*pd : nullptr};
  const std::vector<ConditionSummary> summary =
      run_evaluation(*healthy, *patient, drives, eo, o.episodes, v.seed(), h5, v.provenance(), v.stop_callback());
  std::string line;
  for (const ConditionSummary& c : summary) {
    v.add_figure(c.name + "_falls", static_cast<double>(c.falls));
    v.add_figure(c.name + "_mean_speed", c.mean_speed);
    v.add_figure(c.name + "_mean_duration", c.mean_duration);
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s%s %d/%d fell, %.2f s, %.3f m/s", line.empty() ? "" : "; ", c.name.c_str(),
                  c.falls, o.episodes, c.mean_duration, c.mean_speed);
    line += buf;
  }
  v.set_summary_line(line);
}

}  // namespace exo::study
