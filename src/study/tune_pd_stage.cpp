// exo-tune-pd's check and run (study/stages.h).
#include <cstdio>

#include "core/field_io.h"
#include "io/atomic_file.h"
#include "io/trajectory.h"
#include "study/evaluation.h"
#include "study/pd_tuning.h"
#include "study/stages.h"
#include "study/subject.h"

namespace exo::study {

void check_tune_pd(ConfigCheck& c, const stage::Declaration& s) {
  const Node& pd = s.section(c.root(), "pd_tracking");
  const PdTuningOptions o = make_pd_tuning_options(pd);
  (void)check_evaluation_rollouts(c, s, false);
  (void)make_metrics_options(s.section(c.root(), "metrics"));
  ConfigCheck::require_input(s, field_or_section(pd, o, o.expert), o.expert);
  ConfigCheck::require_output(s, "pd_tracking.h5", ConfigCheck::has_output(s, "pd_tracking.h5"));
}

void run_tune_pd(stage::View& v) {
  const Node& root = v.root();
  const PdTuningOptions o = make_pd_tuning_options(v.section("pd_tracking"));
  const Node& ev = v.section("evaluation");
  const EvaluationOptions e = make_evaluation_options(ev);
  const std::unique_ptr<Subject> healthy =
      load_subject(root, v.base_dir(), e.healthy_subject, v.input(e.healthy_gains));
  const std::unique_ptr<Subject> patient =
      load_subject(root, v.base_dir(), e.patient_subject, v.input(e.patient_gains));
  PdTuningInputs in;
  in.healthy = healthy.get();
  in.patient = patient.get();
  in.env = make_evaluation_env_options(v.section("training.env"), e, ev);
  in.metrics = make_metrics_options(v.section("metrics"));
  in.expert = io::load_trajectories(v.input(o.expert));
  in.seed = v.seed();
  io::make_real_dir(v.dir());
  in.work_dir = v.dir();
  /* the output exists (as its temp file) before the work: a folder that cannot take it fails first, as a full
     disk, not in the middle of CMA-ES's own files */
  io::H5Writer w(v.output("pd_tracking.h5"));
  w.set_provenance(v.provenance());
  const PdTuningResult r = tune_pd_tracking(in, o, v.stop_callback());
  write_pd_tracking(w, r.pd);
  {
    w.set_attribute("/tuning", "validation_dissimilarity", r.cost);
    w.set_attribute("/tuning", "start_dissimilarity", r.start_cost);
    w.set_attribute("/tuning", "zero_gain_dissimilarity", r.zero_cost);
    w.set_attribute("/tuning", "evaluations", static_cast<std::int64_t>(r.evaluations));
    w.set_attribute("/tuning", "validation_falls", static_cast<std::int64_t>(r.falls));
    w.set_attribute("/tuning", "validation_episodes", static_cast<std::int64_t>(o.episodes));
    w.set_attribute("/tuning", "alignment", std::string_view(metrics::to_string(in.metrics.table_alignment)));
  }
  w.commit();
  v.add_figure("validation_dissimilarity", r.cost);
  v.add_figure("zero_gain_dissimilarity", r.zero_cost);
  v.add_figure("validation_falls", static_cast<double>(r.falls));
  v.add_figure("kp_hip", r.pd.gains.kp_hip);
  v.add_figure("kd_hip", r.pd.gains.kd_hip);
  v.add_figure("kp_knee", r.pd.gains.kp_knee);
  v.add_figure("kd_knee", r.pd.gains.kd_knee);
  char line[256];
  std::snprintf(line, sizeof line,
                "pd_tracking: validation dissimilarity %.4g (no torque %.4g), %d/%d fell; kp/kd hip %.4g/%.4g, "
                "knee %.4g/%.4g; %d evaluations",
                r.cost, r.zero_cost, r.falls, o.episodes, r.pd.gains.kp_hip, r.pd.gains.kd_hip, r.pd.gains.kp_knee,
                r.pd.gains.kd_knee, r.evaluations);
  v.set_summary_line(line);
}

}  // namespace exo::study
