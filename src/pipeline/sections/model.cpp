// Schema of the `model` section: which model file, and the simulation options every stage shares.
#include "pipeline/schema.h"

namespace exo::pipeline {

Rule model_section() {
  Rule r = Rule::map("the musculoskeletal model and how it is simulated");
  r.add("file", Rule::input_file("the model description (data/models/h0914v3.yaml), SI units"),
        true);
  Rule sim = Rule::map(
      "how every stage integrates the model (src/sim SimOptions: absent keys keep its defaults, "
      "measured in bench/sim_speed; exactly the keys of sim::sim_option_keys()). Reflex gains are "
      "tuned under one scheme and control step: change them, retune");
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
          Rule::number("step of the fixed-step integrators; a whole fraction of control_step", "s",
                       1e-7, 1));
  sim.add("control_step",
          Rule::number("excitations and exo commands are held this long per step, the reflex "
                       "controller's period (SCONE fixed_control_step_size)",
                       "s", 0, 1, true));
  sim.add("muscles", Rule::boolean("include the 14 muscle-tendon units (false: no muscle force, "
                                   "activations and fibre lengths frozen)"));
  sim.add("contact", Rule::boolean("include the foot-ground contact"));
  sim.add("knee_limits", Rule::boolean("the knee limit torques (the model's limits that are "
                                       "enabled by default)"));
  sim.add("hip_ankle_limits",
          Rule::boolean("also the optional hip and ankle limit torques (disabled by default in "
                        "the model)"));
  sim.add("exo_torque_limit", Rule::number("exo commands are clamped to ± this", "N·m", 0));
  sim.add("fall_com_fraction",
          Rule::number("an episode has fallen when the COM height < this × its height after "
                       "reset (below 1; SCONE termination_height); 0: never",
                       "1", 0, 1));
  sim.add("max_speed",
          Rule::number("any generalized speed above this in magnitude is a numerical blow-up",
                       "rad/s, m/s", 0, std::numeric_limits<double>::infinity(), true));
  sim.add("metabolic_model",
          Rule::one_of("metabolic power of the outputs: wang2012 (SCONE's gait default, basal "
                       "1.51·M) or uchida2016 (basal 1.2·M)",
                       {"wang2012", "uchida2016"}));
  r.add("simulation", sim);
  return r;
}

}  // namespace exo::pipeline
