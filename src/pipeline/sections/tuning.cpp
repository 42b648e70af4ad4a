// Schema of the `tuning` section: reflex-gain tuning per subject (exo-tune: CMA-ES seed + Ceres
// trust region).
#include "pipeline/schema.h"

namespace exo::pipeline {

Rule tuning_section() {
  Rule t = Rule::map("one tuning run (one subject)");
  t.add("subject", Rule::string("a name of the subjects section"));
  t.add("start",
        Rule::input_file(
            "gains to start from (.par); absent: the stage's gains input or controller.params"));
  t.add("reuse",
        Rule::boolean("publish the starting gains unchanged (checked by the verification rollout) "
                      "instead of tuning"));
  t.add("duration", Rule::number("episode length of every tuning rollout (SCONE max_duration)", "s",
                                 0, 600, true));
  t.add("verify_duration",
        Rule::number("the tuned gains must walk this long without falling to be published", "s", 0,
                     600, true));
  t.add("target_speed", Rule::number("target average COM speed; 0: no speed term", "m/s", 0, 5));
  t.add("speed_tolerance",
        Rule::number("published only if |speed − target| ≤ this (0: not checked)", "m/s", 0, 5));
  t.add("speed_weight",
        Rule::number("weight of (v − target)² in the objective", "s^2/m^2", 0, 1e6));
  t.add("min_velocity",
        Rule::number("GaitMeasure min_velocity (MeasureGait10: 1.0, Gait05/Tutorial 5b: 0.5)",
                     "m/s", 0, 5));
  t.add("free", Rule::string_list("parameters to tune (SCONE names); absent: all 35"));
  t.add(
      "episodes",
      Rule::integer("rollouts per evaluation: the start itself, then episodes − 1 starts perturbed "
                    "by N(0, offset_std²) (the same for every candidate); the objective is their "
                    "mean and the verification walks each of them",
                    1, 100));
  t.add("offset_std",
        Rule::number("std of the perturbed starts' coordinate offsets (as expert.*.offset_std)",
                     "rad", 0, 0.5));
  t.add("threads",
        Rule::integer("concurrent rollouts; absent: hardware threads (results do not depend on it)", 1, 1024));
  t.add("cmaes_evaluations",
        Rule::integer("CMA-ES seed budget in evaluations (each `episodes` rollouts); 0: no CMA-ES",
                      0, 1e7));
  t.add("cmaes_population", Rule::integer("CMA-ES λ; 0: 4 + floor(3 ln n)", 0, 10000));
  t.add("cmaes_sigma_factor",
        Rule::number("initial CMA-ES σ = this × each parameter's SCONE std", "1", 0, 1e3, true));
  t.add("ceres_iterations",
        Rule::integer("Ceres trust-region iterations; 0: no Ceres solve", 0, 10000));
  t.add("relative_step",
        Rule::number("central-difference step relative to max(|x|, 0.05)", "1", 0, 1, true));
  return Rule::map_of("per tuning run (healthy, patient)", t);
}

}  // namespace exo::pipeline
