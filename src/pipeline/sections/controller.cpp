// Schema of the `controller` section: the GH2010v12 reflex controller's start (initial guess,
// initial state).
#include "pipeline/schema.h"

namespace exo::pipeline {

Rule controller_section() {
  Rule r = Rule::map("the Geyer-Herr 2010 reflex controller (SCONE ControllerGH2010v12)");
  r.add("params",
        Rule::input_file(
            "initial guess of the 35 parameters, SCONE .par (data/params/gh2010_init.par)"));
  r.add("variant", Rule::one_of("which SCONE ControllerGH2010 (control/gh2010.h): v12 (35 parameters, SCONE's "
                                 "Examples3), v11 (+ the swing pelvis-tilt KV on iliopsoas: 36), v9 (v11's names, "
                                 "negative length feedback allowed on the two swing iliopsoas length reflexes)",
                                 {"v12", "v11", "v9"}));
  r.add("initial_state",
        Rule::string("initial state of the model file every gait episode starts from "
                     "(InitStateH0918Gait10ActA, the one the initial guess was optimised with)"));
  return r;
}

}  // namespace exo::pipeline
