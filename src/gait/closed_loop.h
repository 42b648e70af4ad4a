// The closed reflex loop of SCONE's gait scenarios: every control step the simulator's sensors are
// mapped onto the GH2010 controller's inputs (model-spec §1.6, §2.3), the controller's excitations
// are held over the next control step, and the whole episode is recorded (SCONE SimulationObjective
// with ControllerGH2010v12).
#pragma once

#include <array>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "control/gh2010.h"
#include "core/trajectory.h"
#include "model/model_spec.h"
#include "sim/sim.h"

namespace exo::gait {

/// What the sensor mapping needs of a model, resolved once (body indices and COMs of the spec).
struct SensorMap {
  std::size_t pelvis = 0;              ///< index of "pelvis" in spec.bodies.
  std::array<std::size_t, 2> calcn{};  ///< indices of calcn_r, calcn_l.
  model::Vec3 pelvis_com{};  ///< pelvis body COM in the pelvis frame [m] (pelvis alone, no torso).
  std::array<model::Vec3, 2> calcn_com{};  ///< calcn COMs in their frames [m].
  std::vector<std::size_t>
      spec_to_obs;         ///< per spec.coordinates entry, its slot in sim::kCoordinateNames.
  double body_weight = 0;  ///< M·|g| [N].
};

/// The map for `spec` (throws InputError when pelvis, calcn_r, calcn_l or one of the 9 coordinates
/// is missing).
SensorMap make_sensor_map(const model::ModelSpec& spec, double body_weight);

/// Per leg (r, l): the controller's gait input — load = |GRF| / BW (magnitude, SCONE Leg::GetLoad)
/// and sagittal_pos = x(calcn COM) − x(pelvis COM) in ground [m] from planar kinematics of the
/// observed q.
std::array<control::LegGaitInput, 2> compute_leg_inputs(const model::ModelSpec& spec,
                                                        const SensorMap& map,
                                                        const sim::StepOutputs& out);

/// x of each calcn COM in ground [m] (r, l) for the observed q.
std::array<double, 2> compute_foot_x(const model::ModelSpec& spec, const SensorMap& map,
                                     const sim::StepOutputs& out);

/// Fills the controller input at the current outputs: muscle F/L/V sensors (model muscle order),
/// legs, pelvis tilt and knee angles with their speeds. `muscles` is resized and must outlive
/// `input` (input.muscles views it).
void compute_controller_input(const model::ModelSpec& spec, const SensorMap& map,
                              const sim::StepOutputs& out,
                              std::vector<control::MuscleSensors>& muscles,
                              control::ControllerInput& input);

/// The GH2010 controller (`variant`, default v12) for the model's muscles (actuator order).
control::ControllerSpec make_controller(const sim::Model& model,
                                        control::Gh2010Variant variant = control::Gh2010Variant::kV12);
/// The same controller from the spec and options the model would be built with (no Simbody system: what config
/// validation checks gain names and periods against).
control::ControllerSpec make_controller(const model::ModelSpec& spec, const sim::SimOptions& options,
                                        control::Gh2010Variant variant = control::Gh2010Variant::kV12);

/// How an episode starts (Walker::reset, rollout()). The placement defaults are sim::ResetOptions' own.
struct WalkerStart {
  std::array<double, sim::kNumCoords>
      extra_offsets{};  ///< added to the gains' initial-state offsets [rad | m] (expert episodes perturb with these).
  double initial_load = sim::ResetOptions{}.initial_load;  ///< vertical GRF at placement [BW] (SCONE initial_load).
  double equilibration_activation =
      sim::ResetOptions{}.equilibration_activation;  ///< SCONE initial_equilibration_activation [1].
  bool activations_from_controller = true;  ///< SCONE initialize_activations_from_controller: re-equilibrate the
                                            ///< fibres with the controller's t = 0 excitations.
  /// Integrator-work guard: once the Simbody integrator has taken more than this many steps in the episode,
  /// Walker::step() ends it as kIntegratorFailure; 0 disables it. rollout() sets it to
  /// max_integrator_steps_per_control_step × its control steps.
  long integrator_step_budget = 0;
};

/// Options of one closed-loop episode (SCONE SimulationObjective + ModelOpenSim3 defaults of the
/// gait scenarios).
struct RolloutOptions {
  double duration = 10;  ///< max_duration [s].
  int record_every = 1;  ///< record every n-th control step (1: 200 Hz, 2: 100 Hz), t = 0 too.
  WalkerStart start;      ///< the start: extra offsets, placement, activations (not its step budget).
  /// Optional exo command per control step (kNumExo torques [N·m]) from the current outputs; empty:
  /// no torque.
  std::function<void(const sim::StepOutputs&, std::span<double>)> exo_command;
  /// Optional stop check, called once per control step (true: end the episode with status kOk).
  std::function<bool()> stop;
  /// Integrator-work guard: the episode ends as kIntegratorFailure once the Simbody integrator has
  /// taken more than this many steps per control step on average (a stiff, blown-up state can crawl
  /// for minutes in an error-controlled integrator); 0 disables it.
  double max_integrator_steps_per_control_step = 0;
};

/// One episode's result.
struct RolloutResult {
  sim::SimStatus status = sim::SimStatus::kOk;  ///< kOk: ran the full duration (or was stopped).
  double end_time = 0;                          ///< simulated time reached [s].
  double initial_com_height = 0;                ///< COM height after the initial placement [m].
  double initial_com_x = 0;                     ///< COM x after placement [m].
  double final_com_x = 0;                       ///< COM x at the end [m].
  long integrator_steps = 0;                    ///< Simbody integrator steps taken.
  Trajectory trajectory;  ///< every record_every-th control step from t = 0 (gait::Recorder's blocks); its
                          ///< fell and duration are failed() and end_time, its seed 0.

  /// Whether the episode ended by a fall or a numerical/integrator failure before `duration`.
  bool failed() const { return status != sim::SimStatus::kOk; }
  /// (final − initial COM x) / end_time [m/s] (0 for end_time 0).
  double average_speed() const;
};

/// Runs one episode on a gait::Walker: sets the initial state `init` + the gains' initial-state
/// offsets + options.start.extra_offsets, equilibrates and places it (sim::reset), starts the controller
/// at t = 0 as SCONE does, then alternates controller and sim::step every control step until
/// `duration`, a fall (COM below the sim's fall fraction of its initial height) or a numerical
/// failure (the status says which). Deterministic.
RolloutResult rollout(const sim::Model& model, const control::ControllerSpec& controller,
                      const control::ReflexGains& gains, const model::InitialState& init,
                      const RolloutOptions& options = {});

/// The sim::ResetOptions::offsets for the gains' kInitialOffset parameters (+ `extra`), in
/// kCoordinateNames order; throws InputError for an offset on an unknown coordinate.
std::array<double, sim::kNumCoords> make_offsets(
    const control::ControllerSpec& controller, const control::ReflexGains& gains,
    const std::array<double, sim::kNumCoords>& extra = {});

}  // namespace exo::gait
