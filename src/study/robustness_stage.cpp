// exo-robustness's check and run (study/stages.h).
#include <cstdio>
#include <optional>

#include "core/field_io.h"
#include "io/atomic_file.h"
#include "io/checkpoint.h"
#include "io/json.h"
#include "study/robustness.h"
#include "study/stages.h"

namespace exo::study {

void check_robustness(ConfigCheck& c, const stage::Declaration& s) {
  const EvaluationOptions o = check_evaluation_rollouts(c, s, true);
  const Node& ev = s.section(c.root(), "evaluation");
  check_valid(field_or_section(ev, o, o.robustness), o.robustness.validate(o.duration));
  (void)make_metrics_options(s.section(c.root(), "metrics"));
  ConfigCheck::require_output(s, "robustness.h5", ConfigCheck::has_output(s, "robustness.h5"));
  ConfigCheck::require_output(s, "robustness.json", ConfigCheck::has_output(s, "robustness.json"));
}

void run_robustness(stage::View& v) {
  const Node& root = v.root();
  const Node& ev = v.section("evaluation");
  const EvaluationOptions o = make_evaluation_options(ev);
  check_valid(field_or_section(ev, o, o.robustness), o.robustness.validate(o.duration));
  const std::unique_ptr<Subject> healthy =
      load_subject(root, v.base_dir(), o.healthy_subject, v.input(o.healthy_gains));
  const std::unique_ptr<Subject> patient =
      load_subject(root, v.base_dir(), o.patient_subject, v.input(o.patient_gains));
  const std::string policy_file = v.input(o.policy);
  const io::CheckpointData ck = io::load_checkpoint(policy_file);
  const rl::SnapshotPolicy policy(rl::Snapshot{ck.arrays, ck.texts}, policy_file);
  std::optional<PdTracking> pd;
  if (!o.pd_tracking.empty()) pd = load_pd_tracking(v.input(o.pd_tracking));
  RobustnessInputs in;
  in.healthy = healthy.get();
  in.patient = patient.get();
  in.drives = Drives{&policy, pd ? &*pd : nullptr};
  in.env = make_evaluation_env_options(v.section("training.env"), o, ev);
  in.metrics = make_metrics_options(v.section("metrics"));
  in.seed = v.seed();
  const Node tree = run_robustness(in, o.robustness, v.output("robustness.h5"), v.provenance(), v.stop_callback());
  io::write_file_atomic(v.output("robustness.json"), io::to_json(tree, 2) + "\n");
  std::string line = o.robustness.enabled ? "" : "disabled in this profile (evaluation.robustness.enabled: false)";
  if (o.robustness.enabled)
  for (const Node::Entry& c : tree.at("long_walk").at("conditions").entries()) {
    const double falls = c.value.at("falls").as_double();
    const Node* push = tree.find_path("push.conditions." + c.key);
    double push_falls = 0;
    for (const char* d : {"forward", "backward"})
      if (push && push->find(d)) push_falls += push->at(d).at("falls").as_double();
    v.add_figure(c.key + "_long_walk_falls", falls);
    v.add_figure(c.key + "_push_falls", push_falls);
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s%s: %g/%d fell in %g s, %g/%d pushes", line.empty() ? "" : "; ",
                  c.key.c_str(), falls, o.robustness.episodes, o.robustness.long_duration, push_falls,
                  2 * o.robustness.episodes);
    line += buf;
  }
  v.set_summary_line(line);
}

}  // namespace exo::study
