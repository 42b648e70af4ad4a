// Schema of the `evaluation` section: the 10-rollout comparison healthy / pathological / corrected (exo-evaluate).
#include "pipeline/schema.h"

namespace exo::pipeline {

Rule evaluation_section() {
  Rule e = Rule::map("rollouts of the three conditions (exo-evaluate)");
  e.add("episodes", Rule::integer("rollouts per condition (the same seeds for each)", 1, 10000));
  e.add("duration", Rule::number("length of each rollout (ends earlier on a fall)", "s", 0, 3600, true));
  e.add("healthy_subject", Rule::string("subject of the healthy condition"));
  e.add("healthy_gains", Rule::string("the stage input (as written) with the healthy reflex gains"));
  e.add("patient_subject", Rule::string("subject of the pathological and corrected conditions"));
  e.add("patient_gains", Rule::string("the stage input (as written) with the patient's reflex gains"));
  e.add("policy", Rule::string("the stage input (as written) with the trained policy checkpoint"));
  return e;
}

}  // namespace exo::pipeline
