// Schema of the `model` section: which model file, and the simulation options every stage shares.
#include "pipeline/schema.h"

namespace exo::pipeline {

Rule model_section() {
  Rule r = Rule::map("the musculoskeletal model and how it is simulated");
  r.add("file", Rule::input_file("the model description (data/models/h0914v3.yaml), SI units"),
        true);
  Rule sim = Rule::map(
      "how every stage integrates the model (src/sim SimOptions; absent keys keep its defaults, "
      "measured in bench/sim_speed). Reflex gains are tuned under one scheme: change it, retune");
  sim.add(
      "integrator",
      Rule::one_of("semi_implicit_euler (default: our fixed-step loop, implicit in the contact "
                   "and limit damping, about 100x real time at the default 1e-3 s; the committed "
                   "gains are tuned under it), semi_explicit_euler2 (error-controlled, accurate, "
                   "about 15x), symplectic_euler (our explicit fixed-step loop, stable below about "
                   "4e-4 s: set fixed_step), semi_explicit_euler (Simbody's fixed step), "
                   "runge_kutta3, runge_kutta_merson",
                   {"semi_explicit_euler2", "semi_implicit_euler", "symplectic_euler",
                    "semi_explicit_euler", "runge_kutta3", "runge_kutta_merson"}));
  sim.add("accuracy",
          Rule::number("relative accuracy of the error-controlled integrators", "1", 1e-12, 0.5));
  sim.add("max_step",
          Rule::number("largest step of the error-controlled integrators", "s", 1e-7, 1));
  sim.add("fixed_step",
          Rule::number("step of the fixed-step integrators (default 1e-3); a whole fraction of "
                       "the 5 ms control step",
                       "s", 1e-7, 0.005));
  r.add("simulation", sim);
  return r;
}

}  // namespace exo::pipeline
