// The schema rule of every config section that an options struct declares, built from the declarations
// (core/fields.h): the same keys, types, units and ranges as the readers, so the schema cannot drift from them.
// pipeline may not use study: these reach the schema through the loader's hook (pipeline::LoadOptions::sections,
// set by app::load_options; pipeline::install_section_rules).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/field_io.h"
#include "core/rule.h"
#include "sim/sim.h"
#include "study/comparison.h"
#include "study/evaluation.h"
#include "study/expert.h"
#include "study/figures.h"
#include "study/pd_tuning.h"
#include "study/sweep.h"
#include "study/training.h"
#include "study/tuning.h"

namespace exo::study {

/// Dotted path of a section (or sub-path: model.simulation) → its rule, in the schema's order.
inline std::vector<std::pair<std::string, Rule>> config_section_rules() {
  std::vector<std::pair<std::string, Rule>> r;
  r.emplace_back("model.simulation",
                 fields_rule<sim::SimOptions>(
                     "how every stage integrates the model (src/sim SimOptions: absent keys keep its defaults, "
                     "measured in bench/sim_speed; exactly the keys of sim::sim_option_keys()). Reflex gains are "
                     "tuned under one scheme and control step: change them, retune"));
  r.emplace_back("tuning", Rule::map_of("per tuning run (healthy, patient)",
                                        fields_rule<TuningConfig>("one tuning run (one subject)")));
  r.emplace_back("expert", Rule::map_of("per data set (healthy, patient)",
                                        fields_rule<ExpertOptions>("one recorded data set")));
  r.emplace_back("training", fields_rule<TrainingConfig>("GAIL + PPO on the exoskeleton environment (exo-train)"));
  r.emplace_back("evaluation", fields_rule<EvaluationOptions>("rollouts of every condition of core/conditions.h (exo-evaluate)"));
  r.emplace_back("pd_tracking", fields_rule<PdTuningOptions>("the non-learning baseline's PD gains, tuned on validation "
                                                             "seeds (exo-tune-pd)"));
  r.emplace_back("sweep", fields_rule<SweepOptions>("the reward-weight sweep (exo-sweep): train, validate and compare "
                                                    "every point × training seed"));
  r.emplace_back("metrics", fields_rule<MetricsOptions>(
                                "comparison of every condition's rollouts with the healthy reference (src/metrics)"));
  r.emplace_back("render", fields_rule<FigureOptions>("the figures (OSMesa filmstrips, gnuplot plots)"));
  return r;
}

}  // namespace exo::study
