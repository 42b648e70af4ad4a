// The steppable closed reflex loop (reset, SCONE's re-equilibration with the controller's t = 0
// excitations, then controller → sim::step every control step), advanced one control step at a time
// by the caller, who supplies the exo torques of each step. gait::rollout() (whole episodes:
// tuning, expert data, evaluation) and the exoskeleton environment (src/env) both step it, so there
// is one closed loop (tests/gait/walker_test.cpp).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "control/gh2010.h"
#include "gait/closed_loop.h"
#include "gait/recorder.h"
#include "model/model_spec.h"
#include "sim/sim.h"

namespace exo::gait {

/// Seed-drawn perturbations of the initial offsets: N(0, std²) on each coordinate except pelvis_tx
/// and pelvis_ty (the scheme of exo-expert's episodes k > 0), from exo::Rng(seed). std = 0 gives
/// zeros.
std::array<double, sim::kNumCoords> draw_offsets(std::uint64_t seed, double std);

/// The seed of recorded episode k of a stage whose seed is `stage_seed`: derive_seed(stage_seed, "episode_<k>")
/// (exo-expert's episodes, exo-evaluate's rollouts, exo-walk --episodes).
std::uint64_t episode_seed(std::uint64_t stage_seed, int k);
/// The extra start offsets of recorded episode k: zeros for k = 0 (the gains' own start), else
/// draw_offsets(episode_seed(stage_seed, k), std).
std::array<double, sim::kNumCoords> episode_offsets(std::uint64_t stage_seed, int k, double std);

/// One closed-loop episode in progress. Holds references to the model, controller and gains given
/// to reset(), which must outlive the walker (or the next reset()). Not thread-safe; one walker per
/// thread.
class Walker {
 public:
  /// Builds the simulation data for `model` (which must outlive the walker).
  explicit Walker(const sim::Model& model);

  /// Starts an episode at `init` + the gains' offsets + start.extra_offsets exactly as rollout()
  /// does; returns the status (kOk, or a numerical failure of the placement). The controller has
  /// computed the excitations for the first step.
  sim::SimStatus reset(const control::ControllerSpec& controller, const control::ReflexGains& gains,
                       const model::InitialState& init, const WalkerStart& start = {});

  /// Advances one control step (controller.control_step) holding the current excitations and
  /// `exo_command` (sim::kNumExo torques [N·m], kExoCoordinateNames order; clamped to
  /// ±exo_torque_limit by the sim), then lets the controller compute the next excitations when the
  /// state is valid (kOk or kFell). After a failure or a fall, further calls return the same status
  /// without advancing. A step that advanced normally but spent the start's integrator_step_budget
  /// returns kIntegratorFailure (budget_exhausted() then says so; the outputs and the next
  /// excitations are still those of the valid state reached).
  sim::SimStatus step(std::span<const double> exo_command);
  /// Whether the last step() ended the episode because the integrator-step budget was spent.
  bool budget_exhausted() const { return budget_exhausted_; }

  /// A push: the external force [N] in ground at the torso COM (sim::set_external_force), held over the following
  /// steps until set again; reset() clears it.
  void set_external_force(const std::array<double, 3>& force) { sim::set_external_force(data_, force); }

  /// Status of the last reset()/step().
  sim::SimStatus status() const { return status_; }
  /// Outputs at the current time.
  const sim::StepOutputs& outputs() const { return data_.outputs(); }
  /// Excitations the controller computed for the next step (model muscle order).
  const std::vector<double>& excitations() const { return excitation_; }
  const control::ReflexState& reflex_state() const { return reflex_; }
  /// COM height and x right after the initial placement [m].
  double initial_com_height() const { return initial_com_height_; }
  double initial_com_x() const { return initial_com_x_; }
  const sim::Model& model() const { return model_; }
  const SensorMap& sensor_map() const { return map_; }
  /// Simbody integrator steps since reset.
  long integrator_steps() const { return data_.num_steps(); }
  /// The simulation data (integrator statistics, time).
  const sim::SimData& sim_data() const { return data_; }

  /// Appends the episode's complete state as one block (core/state_vector.h): the simulation (sim::save_state),
  /// the controller's gait states and delay buffers, the excitations computed for the next step, the status, the
  /// integrator-step budget and the placement's COM, plus the gains (to check them on restore). The sensor
  /// inputs are recomputed every step and are not part of it.
  void save_state(StateWriter& out) const;
  /// Continues the episode of a save_state() block, written by a walker on an identical model, under
  /// `controller` and `gains` (those of the saved episode; they must outlive the walker or the next reset()):
  /// the next step() gives exactly what the saved walker's next step() gave. InputError naming the block when it
  /// does not fit (another version, model, controller or gains).
  void restore_state(const control::ControllerSpec& controller, const control::ReflexGains& gains,
                     StateReader& in);

  /// Appends the current sample to `recorder` (made for the model's muscles): the row rollout() records.
  void record(Recorder& recorder) const;

 private:
  const sim::Model& model_;
  SensorMap map_;
  sim::SimData data_;
  const control::ControllerSpec* controller_ = nullptr;
  const control::ReflexGains* gains_ = nullptr;
  control::ReflexState reflex_;
  std::vector<control::MuscleSensors> sensors_;
  control::ControllerInput input_;
  std::vector<double> excitation_;
  sim::SimStatus status_ = sim::SimStatus::kNumericalFailure;
  long integrator_step_budget_ = 0;
  bool budget_exhausted_ = false;
  double initial_com_height_ = 0, initial_com_x_ = 0;
};

}  // namespace exo::gait
