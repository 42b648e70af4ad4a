#include "gait/walker.h"

#include <algorithm>
#include <string>

#include "core/error.h"
#include "core/rng.h"

namespace exo::gait {

std::array<double, sim::kNumCoords> draw_offsets(std::uint64_t seed, double std) {
  EXO_DEMAND(std >= 0, "offset std >= 0");
  std::array<double, sim::kNumCoords> off{};
  if (std == 0) return off;
  Rng rng(seed);
  for (std::size_t c = 0; c < off.size(); ++c)
    if (c != 1 && c != 2) off[c] = std * rng.normal();  // not pelvis_tx / pelvis_ty
  return off;
}

std::uint64_t episode_seed(std::uint64_t stage_seed, int k) {
  return derive_seed(stage_seed, "episode_" + std::to_string(k));
}

std::array<double, sim::kNumCoords> episode_offsets(std::uint64_t stage_seed, int k, double std) {
  if (k == 0) return {};
  return draw_offsets(episode_seed(stage_seed, k), std);
}

Walker::Walker(const sim::Model& model)
    : model_(model), map_(make_sensor_map(model.spec(), model.body_weight())), data_(model) {}

sim::SimStatus Walker::reset(const control::ControllerSpec& controller,
                             const control::ReflexGains& gains, const model::InitialState& init,
                             const WalkerStart& start) {
  EXO_DEMAND(gains.values.size() == controller.layout.size(), "gains match the controller layout");
  const model::ModelSpec& spec = model_.spec();
  controller_ = &controller;
  gains_ = &gains;
  sim::ResetOptions ro;
  ro.offsets = make_offsets(controller, gains, start.extra_offsets);
  ro.initial_load = start.initial_load;
  ro.equilibration_activation = start.equilibration_activation;
  const sim::Pose pose = sim::make_pose(spec, init);
  reflex_ = control::make_reflex_state(controller);
  integrator_step_budget_ = start.integrator_step_budget;
  budget_exhausted_ = false;
  excitation_.assign(spec.muscles.size(), controller.min_excitation);

  status_ = sim::reset(data_, pose, ro);
  if (status_ == sim::SimStatus::kOk) {
    compute_controller_input(spec, map_, data_.outputs(), sensors_, input_);
    control::compute_excitations(controller, gains, input_, reflex_, excitation_);
    if (start.activations_from_controller) {
      ro.activations = excitation_;
      status_ = sim::reset(data_, pose, ro);
      if (status_ == sim::SimStatus::kOk) {
        compute_controller_input(spec, map_, data_.outputs(), sensors_, input_);
        control::compute_excitations(controller, gains, input_, reflex_, excitation_);
      }
    }
  }
  initial_com_height_ = data_.outputs().com_position[1];
  initial_com_x_ = data_.outputs().com_position[0];
  return status_;
}

sim::SimStatus Walker::step(std::span<const double> exo_command) {
  EXO_DEMAND(controller_ != nullptr, "Walker::step after reset");
  EXO_DEMAND(exo_command.size() == static_cast<std::size_t>(sim::kNumExo), "4 exo torques");
  if (status_ != sim::SimStatus::kOk) return status_;
  status_ = sim::step(data_, excitation_, exo_command);
  if (status_ == sim::SimStatus::kOk || status_ == sim::SimStatus::kFell) {
    compute_controller_input(model_.spec(), map_, data_.outputs(), sensors_, input_);
    control::compute_excitations(*controller_, *gains_, input_, reflex_, excitation_);
  }
  if (status_ == sim::SimStatus::kOk && integrator_step_budget_ > 0 &&
      data_.num_steps() > integrator_step_budget_) {
    budget_exhausted_ = true;
    status_ = sim::SimStatus::kIntegratorFailure;
  }
  return status_;
}

namespace {
constexpr std::int64_t kWalkerStateTag = 0x574B52;  // "WKR"
constexpr int kWalkerStateVersion = 1;
}  // namespace

void Walker::save_state(StateWriter& out) const {
  EXO_DEMAND(controller_ != nullptr, "Walker::save_state after reset");
  const std::size_t b = out.begin(kWalkerStateTag, kWalkerStateVersion);
  out.put_int(static_cast<std::int64_t>(gains_->values.size()));
  out.put(gains_->values);
  out.put_int(static_cast<std::int64_t>(excitation_.size()));
  out.put(excitation_);
  out.put_int(static_cast<int>(status_));
  out.put_int(integrator_step_budget_);
  out.put_bool(budget_exhausted_);
  out.put(initial_com_height_);
  out.put(initial_com_x_);
  control::save_reflex_state(reflex_, out);
  sim::save_state(data_, out);
  out.end(b);
}

void Walker::restore_state(const control::ControllerSpec& controller, const control::ReflexGains& gains,
                           StateReader& in) {
  EXO_DEMAND(gains.values.size() == controller.layout.size(), "gains match the controller layout");
  StateReader r = in.block(kWalkerStateTag, kWalkerStateVersion, "walker");
  const auto ng = static_cast<std::int64_t>(gains.values.size());
  r.get_int("gains", ng, ng);
  const std::span<const double> g = r.get(gains.values.size());
  if (!std::equal(g.begin(), g.end(), gains.values.begin())) r.fail("the gains differ from the saved episode's");
  const auto nm = static_cast<std::int64_t>(model_.spec().muscles.size());
  r.get_int("excitations", nm, nm);
  const std::span<const double> ex = r.get(static_cast<std::size_t>(nm));
  std::vector<double> excitation(ex.begin(), ex.end());
  const auto status = static_cast<sim::SimStatus>(r.get_int("status", 0, 3));
  const long budget = static_cast<long>(r.get_int("integrator_step_budget", 0, 1L << 50));
  const bool exhausted = r.get_bool("budget_exhausted");
  const double com_height = r.get_finite("initial_com_height"), com_x = r.get_finite("initial_com_x");
  control::ReflexState reflex = control::restore_reflex_state(controller, r);
  sim::restore_state(data_, r);
  r.expect_end();
  controller_ = &controller;
  gains_ = &gains;
  excitation_ = std::move(excitation);
  status_ = status;
  integrator_step_budget_ = budget;
  budget_exhausted_ = exhausted;
  initial_com_height_ = com_height;
  initial_com_x_ = com_x;
  reflex_ = std::move(reflex);
}

void Walker::record(Recorder& recorder) const {
  const sim::StepOutputs& o = data_.outputs();
  recorder.append(o, compute_foot_x(model_.spec(), map_, o), excitation_, &reflex_);
}

}  // namespace exo::gait
