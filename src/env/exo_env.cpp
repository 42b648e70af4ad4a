#include "env/exo_env.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "core/error.h"
#include "core/field_io.h"
#include "core/state_vector.h"
#include "model/kinematics.h"

namespace exo::env {
namespace {

constexpr int kTx = 1;
const std::vector<std::string> kTermNames = {"velocity", "grf", "limit", "sim_failure"};
/* the index of the simulator-failure term in kTermNames (after the three task terms) */
constexpr std::size_t kSimFailureTerm = 3;
constexpr std::int64_t kEnvStateTag = 0x455856;  // "EXV"
constexpr int kEnvStateVersion = 1;

bool multiple_of(double a, double b) {
  const double r = a / b;
  return r >= 1 - 1e-9 && std::abs(r - std::round(r)) < 1e-9;
}

}  // namespace

std::string non_finite_action_message(std::span<const double> action, double time, long step) {
  std::string m;
  for (std::size_t j = 0; j < action.size() && j < sim::kExoCoordinateNames.size(); ++j)
    if (!std::isfinite(action[j])) {
      m = "action[" + std::to_string(j) + "] (" + sim::kExoCoordinateNames[j] + ") is " +
          (std::isnan(action[j]) ? "NaN" : action[j] > 0 ? "+inf" : "-inf");
      break;
    }
  if (m.empty()) m = "the action is finite";
  char b[96];
  std::snprintf(b, sizeof b, " at policy step %ld (t = %.3f s)", step, time);
  return m + b;
}

std::optional<std::string> ExoEnvOptions::validate() const {
  if (!(policy_period > 0)) return "policy_period must be > 0";
  if (!(episode_duration > 0)) return "episode_duration must be > 0";
  if (!multiple_of(episode_duration, policy_period))
    return "episode_duration must be a multiple of policy_period";
  if (!(action_scale > 0)) return "action_scale must be > 0";
  if (!(offset_std >= 0)) return "offset_std must be >= 0";
  if (!(torso_min_height >= 0)) return "torso_min_height must be >= 0";
  if (!(max_integrator_steps_per_control_step >= 0))
    return "max_integrator_steps_per_control_step must be >= 0";
  if (!std::isfinite(target_velocity) || !std::isfinite(grf_threshold))
    return "target_velocity/grf_threshold";
  for (const auto& [k, w] : task_weights)
    if (std::find(kTermNames.begin(), kTermNames.end(), k) == kTermNames.end())
      return "task_weights: unknown term \"" + k + "\"";
  return std::nullopt;
}

std::optional<std::string> ExoEnvOptions::validate_for(double control_step) const {
  if (auto err = validate()) return err;
  if (!multiple_of(policy_period, control_step)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "policy_period: expected a whole multiple of the control step %g s, got %g",
                  control_step, policy_period);
    return std::string(buf);
  }
  return std::nullopt;
}

const std::vector<std::string>& env_option_keys() { return declared_keys<ExoEnvOptions>(); }

ExoEnvOptions make_env_options(const Node& node) {
  ExoEnvOptions o;
  read_fields(node, o);
  if (auto err = o.validate()) node.fail(*err);
  return o;
}

std::vector<std::string> reward_term_names() { return kTermNames; }

std::array<double, 3> task_reward_terms(const sim::StepOutputs& out, double body_weight,
                                        const ExoEnvOptions& options) {
  const double v = out.trunk_velocity[0];
  const double dv = v - options.target_velocity;
  const double r_v = v < options.target_velocity ? std::exp(-dv * dv) : 1.0;
  double f2 = 0;
  for (int i = 0; i < 3; ++i) f2 += (out.grf_r[i] + out.grf_l[i]) * (out.grf_r[i] + out.grf_l[i]);
  const double r_grf = std::max(0.0, std::sqrt(f2) / body_weight - options.grf_threshold);
  double lim = 0;
  for (double t : out.limit_torque) lim += std::abs(t);
  return {r_v, r_grf, lim / static_cast<double>(out.limit_torque.size())};
}

std::array<double, sim::kNumObs> make_observation(const sim::StepOutputs& out) {
  std::array<double, sim::kNumObs> o = out.observation;
  o[kTx] = 0.0;
  return o;
}

std::array<double, sim::kNumObs> expert_observation(const double* q, const double* qdot) {
  std::array<double, sim::kNumObs> o{};
  for (int i = 0; i < sim::kNumCoords; ++i) {
    o[i] = q[i];
    o[sim::kNumCoords + i] = qdot[i];
  }
  o[kTx] = 0.0;
  return o;
}

ExoEnv::ExoEnv(const sim::Model& model, const control::ControllerSpec& controller,
               const control::ReflexGains& gains, const model::InitialState& init,
               const ExoEnvOptions& options)
    : controller_(controller), gains_(gains), init_(init), options_(options), walker_(model) {
  if (auto err = options_.validate_for(controller.control_step)) throw InputError("env", *err);
  substeps_ = static_cast<int>(std::lround(options_.policy_period / controller.control_step));
  max_steps_ = static_cast<int>(std::lround(options_.episode_duration / options_.policy_period));
  const model::ModelSpec& spec = model.spec();
  bool found = false;
  for (std::size_t i = 0; i < spec.bodies.size(); ++i)
    if (spec.bodies[i].name == "torso") {
      torso_ = i;
      torso_com_ = spec.bodies[i].com;
      found = true;
    }
  if (!found) throw InputError(spec.name, "the exo environment needs a body \"torso\"");
  for (const std::string& n : kTermNames) {
    auto it = options_.task_weights.find(n);
    weights_.push_back(it == options_.task_weights.end() ? 0.0 : it->second);
  }
}

double ExoEnv::torso_height() const {
  const model::ModelSpec& spec = walker_.model().spec();
  const gait::SensorMap& map = walker_.sensor_map();
  std::vector<double> q(map.spec_to_obs.size());
  for (std::size_t i = 0; i < q.size(); ++i)
    q[i] = walker_.outputs().observation[map.spec_to_obs[i]];
  const std::vector<model::BodyPose> poses = model::compute_body_poses(spec, q);
  return model::to_ground(poses[torso_], torso_com_)[1];
}

std::vector<double> ExoEnv::reset(std::uint64_t seed) {
  gait::WalkerStart start;
  start.extra_offsets = gait::draw_offsets(seed, options_.offset_std);
  start.integrator_step_budget =
      std::lround(options_.max_integrator_steps_per_control_step * static_cast<double>(max_steps_) *
                  static_cast<double>(substeps_));
  const sim::SimStatus st = walker_.reset(controller_, gains_, init_, start);
  if (st != sim::SimStatus::kOk)
    throw std::runtime_error(std::string("exo env: the initial state fails (") +
                             sim::to_string(st) + ")");
  steps_ = 0;
  fell_ = false;
  done_ = false;
  started_ = true;
  push_.reset();
  push_impulse_ = 0;
  push_applied_from_ = std::numeric_limits<double>::quiet_NaN();
  end_status_ = sim::SimStatus::kOk;
  last_obs_ = make_observation(walker_.outputs());
  return {last_obs_.begin(), last_obs_.end()};
}

rl::StepResult ExoEnv::step(std::span<const double> action) {
  EXO_DEMAND(!done_, "ExoEnv::step after the episode ended (call reset)");
  EXO_DEMAND(action.size() == static_cast<std::size_t>(sim::kNumExo), "4 actions");
  std::array<double, sim::kNumExo> torque{};
  for (int j = 0; j < sim::kNumExo; ++j) {
    if (!std::isfinite(action[j]))
      throw std::runtime_error(non_finite_action_message(action, walker_.outputs().time, steps_ + 1));
    const double a = std::clamp(action[j], -1.0, 1.0);
    torque[j] = options_.action_scale * a;
  }
  sim::SimStatus st = sim::SimStatus::kOk;
  for (int s = 0; s < substeps_ && st == sim::SimStatus::kOk; ++s) {
    if (push_) apply_push();
    st = walker_.step(torque);
  }
  ++steps_;
  rl::StepResult r;
  r.info.reward_terms.assign(kTermNames.size(), 0.0);
  const bool failed =
      st == sim::SimStatus::kNumericalFailure || st == sim::SimStatus::kIntegratorFailure;
  if (failed) {
    ++failures_;
    end_status_ = st;
    r.info.reward_terms[kSimFailureTerm] = 1.0;
    r.terminated = true;
  } else {
    const sim::StepOutputs& out = walker_.outputs();
    const std::array<double, 3> t = task_reward_terms(out, walker_.model().body_weight(), options_);
    std::copy(t.begin(), t.end(), r.info.reward_terms.begin());
    /* the COM criterion is the simulator's (model.simulation.fall_com_fraction: status kFell), the torso's is ours */
    const bool torso_fall =
        options_.torso_min_height > 0 && torso_height() < options_.torso_min_height;
    fell_ = st == sim::SimStatus::kFell || torso_fall;
    if (fell_) end_status_ = sim::SimStatus::kFell;
    r.terminated = fell_;
    last_obs_ = make_observation(out);
  }
  r.truncated = !r.terminated && steps_ >= max_steps_;
  done_ = r.terminated || r.truncated;
  for (std::size_t i = 0; i < weights_.size(); ++i)
    r.reward += weights_[i] * r.info.reward_terms[i];
  r.observation.assign(last_obs_.begin(), last_obs_.end());
  return r;
}

void ExoEnv::schedule_push(const Push& push) {
  EXO_DEMAND(started_ && !done_, "ExoEnv::schedule_push in an episode (after reset)");
  EXO_DEMAND(std::isfinite(push.start) && std::isfinite(push.force) && push.duration >= 0, "a finite push");
  push_ = push;
}

void ExoEnv::apply_push() {
  const double t = walker_.outputs().time, tol = 1e-9;
  const bool on = t >= push_->start - tol && t < push_->start + push_->duration - tol;
  walker_.set_external_force({on ? push_->force : 0.0, 0.0, 0.0});
  if (!on) return;
  if (!std::isfinite(push_applied_from_)) push_applied_from_ = t;
  push_impulse_ += push_->force * controller_.control_step;
}

std::optional<std::vector<double>> ExoEnv::snapshot_state() const {
  std::vector<double> v;
  StateWriter w(v);
  const std::size_t b = w.begin(kEnvStateTag, kEnvStateVersion);
  w.put_int(substeps_);
  w.put_int(max_steps_);
  w.put_bool(started_);
  w.put_int(steps_);
  w.put_int(failures_);
  w.put_bool(fell_);
  w.put_bool(done_);
  w.put_int(static_cast<int>(end_status_));
  w.put(last_obs_);
  if (started_) walker_.save_state(w);
  w.end(b);
  return v;
}

void ExoEnv::restore_state(std::span<const double> state) {
  StateReader all(state, "exo env state");
  StateReader r = all.block(kEnvStateTag, kEnvStateVersion, "env");
  r.get_int("substeps", substeps_, substeps_);
  r.get_int("max_steps", max_steps_, max_steps_);
  const bool started = r.get_bool("started");
  const int steps = static_cast<int>(r.get_int("steps", 0, max_steps_));
  const long failures = static_cast<long>(r.get_int("failures", 0, 1L << 50));
  const bool fell = r.get_bool("fell"), done = r.get_bool("done");
  const auto status = static_cast<sim::SimStatus>(r.get_int("end_status", 0, 3));
  std::array<double, sim::kNumObs> obs{};
  const std::span<const double> o = r.get(obs.size());
  std::copy(o.begin(), o.end(), obs.begin());
  if (started) walker_.restore_state(controller_, gains_, r);
  r.expect_end();
  all.expect_end();
  if (!started && !done) r.fail("an episode runs without a start");
  started_ = started;
  steps_ = steps;
  failures_ = failures;
  fell_ = fell;
  done_ = done;
  end_status_ = status;
  last_obs_ = obs;
}

}  // namespace exo::env
