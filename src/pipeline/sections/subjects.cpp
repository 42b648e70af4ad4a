// Schema of the `subjects` section: named subjects as muscle-property scalings of the model.
#include "pipeline/schema.h"

namespace exo::pipeline {

Rule subjects_section() {
  Rule factors = Rule::map("property factors of the selected muscles (multiplicative, > 0)");
  const char* props[] = {"max_isometric_force",      "optimal_fiber_length",     "tendon_slack_length",
                         "pennation_angle",          "max_contraction_velocity", "activation_time_constant",
                         "deactivation_time_constant"};
  for (const char* p : props) factors.add(p, Rule::number(std::string("factor on ") + p, "1", 0.0, 100.0, true));
  Rule subject = Rule::map("one subject");
  subject.add("desc", Rule::string("what this subject represents"));
  subject.add("muscles",
              Rule::map_of("muscle or group (hamstrings = both sides, hamstrings_r = one side, all) → factors",
                           factors));
  return Rule::map_of("named subjects (healthy, patient, ...); an empty subject is the model as it is", subject);
}

}  // namespace exo::pipeline
