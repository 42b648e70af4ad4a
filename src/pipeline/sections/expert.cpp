// Schema of the `expert` section: the recorded reflex gaits (exo-expert: expert.h5 for the healthy
// subject, patient.h5 for the patient without exoskeleton).
#include "pipeline/schema.h"

namespace exo::pipeline {

Rule expert_section() {
  Rule e = Rule::map("one recorded data set");
  e.add("subject", Rule::string("a name of the subjects section"));
  e.add("episodes", Rule::integer("episodes to record", 1, 100000));
  e.add("duration", Rule::number("length of each episode", "s", 0, 3600, true));
  e.add("rate",
        Rule::number("recording rate (the policy rate); a divisor of the 200 Hz control rate", "Hz",
                     0, 200, true));
  e.add("offset_std",
        Rule::number("std of the random perturbation of the initial coordinate offsets of episodes "
                     "after the first (episode 0 is unperturbed)",
                     "rad", 0, 0.5));
  e.add("require_no_fall", Rule::boolean("fail when an episode falls"));
  return Rule::map_of("per data set (healthy, patient)", e);
}

}  // namespace exo::pipeline
