// Schema of the `metrics` section (exo-metrics): how rollouts are compared with the healthy reference.
#include "pipeline/schema.h"

namespace exo::pipeline {

Rule metrics_section() {
  Rule r = Rule::map("comparison of every condition's rollouts with the healthy reference (src/metrics)");
  r.add("skip_initial",
        Rule::number("seconds dropped at the start of every episode (the reflex gait's start transient)", "s", 0,
                     3600));
  r.add("window",
        Rule::number("the fixed comparison window's end (every rollout compared over [skip_initial, window]; one that "
                     "fell held to it); absent or 0: the evaluation's episode duration",
                     "s", 0, 3600));
  r.add("table_alignment", Rule::one_of("the alignment whose values fill Table 1 (all three are computed)",
                                        {"time", "gait_cycle", "dtw"}));
  r.add("grf_normalisation", Rule::one_of("scaling of the ground-contact-force term of the dissimilarity",
                                          {"body_weight", "standardised", "newton"}));
  r.add("dtw_band", Rule::number("Sakoe–Chiba band of the DTW alignment, as a fraction of the longer series",
                                 "1", 0, 1, true));
  return r;
}

}  // namespace exo::pipeline
