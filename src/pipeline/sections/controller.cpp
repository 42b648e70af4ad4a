// Schema of the `controller` section: the GH2010v12 reflex controller's start (initial guess,
// initial state).
#include "pipeline/schema.h"

namespace exo::pipeline {

Rule controller_section() {
  Rule r = Rule::map("the Geyer-Herr 2010 reflex controller (SCONE ControllerGH2010v12)");
  r.add("params",
        Rule::input_file(
            "initial guess of the 35 parameters, SCONE .par (data/params/gh2010_init.par)"));
  r.add("initial_state",
        Rule::string("initial state of the model file every gait episode starts from "
                     "(InitStateH0918Gait10ActA, the one the initial guess was optimised with)"));
  return r;
}

}  // namespace exo::pipeline
