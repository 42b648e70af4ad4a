#include "gait/closed_loop.h"

#include <cmath>

#include "core/error.h"
#include "gait/recorder.h"
#include "gait/walker.h"
#include "model/kinematics.h"

namespace exo::gait {
namespace {

std::size_t body_index(const model::ModelSpec& spec, const std::string& name) {
  for (std::size_t i = 0; i < spec.bodies.size(); ++i)
    if (spec.bodies[i].name == name) return i;
  throw InputError(spec.name, "the gait controller needs a body \"" + name + "\"");
}

int obs_slot(const std::string& name) {
  for (int i = 0; i < sim::kNumCoords; ++i)
    if (name == sim::kCoordinateNames[static_cast<std::size_t>(i)]) return i;
  return -1;
}

/* the observed q in spec.coordinates order */
std::vector<double> spec_q(const SensorMap& map, const sim::StepOutputs& out) {
  std::vector<double> q(map.spec_to_obs.size());
  for (std::size_t i = 0; i < q.size(); ++i) q[i] = out.observation[map.spec_to_obs[i]];
  return q;
}

double norm3(const std::array<double, 3>& v) {
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

}  // namespace

SensorMap make_sensor_map(const model::ModelSpec& spec, double body_weight) {
  EXO_DEMAND(body_weight > 0, "body weight > 0");
  SensorMap m;
  m.pelvis = body_index(spec, "pelvis");
  m.calcn = {body_index(spec, "calcn_r"), body_index(spec, "calcn_l")};
  m.pelvis_com = spec.bodies[m.pelvis].com;
  m.calcn_com = {spec.bodies[m.calcn[0]].com, spec.bodies[m.calcn[1]].com};
  if (spec.coordinates.size() != static_cast<std::size_t>(sim::kNumCoords))
    throw InputError(spec.name,
                     "expected 9 coordinates, got " + std::to_string(spec.coordinates.size()));
  for (const model::Coordinate& c : spec.coordinates) {
    const int s = obs_slot(c.name);
    if (s < 0)
      throw InputError(spec.name, "coordinate \"" + c.name + "\" is not one of the 9 of H0914");
    m.spec_to_obs.push_back(static_cast<std::size_t>(s));
  }
  m.body_weight = body_weight;
  return m;
}

std::array<double, 2> compute_foot_x(const model::ModelSpec& spec, const SensorMap& map,
                                     const sim::StepOutputs& out) {
  const std::vector<model::BodyPose> poses = model::compute_body_poses(spec, spec_q(map, out));
  std::array<double, 2> x{};
  for (int leg = 0; leg < 2; ++leg)
    x[leg] = model::to_ground(poses[map.calcn[leg]], map.calcn_com[leg])[0];
  return x;
}

std::array<control::LegGaitInput, 2> compute_leg_inputs(const model::ModelSpec& spec,
                                                        const SensorMap& map,
                                                        const sim::StepOutputs& out) {
  const std::vector<model::BodyPose> poses = model::compute_body_poses(spec, spec_q(map, out));
  const double pelvis_x = model::to_ground(poses[map.pelvis], map.pelvis_com)[0];
  std::array<control::LegGaitInput, 2> legs{};
  for (int leg = 0; leg < 2; ++leg) {
    legs[leg].load = norm3(leg == 0 ? out.grf_r : out.grf_l) / map.body_weight;
    legs[leg].sagittal_pos =
        model::to_ground(poses[map.calcn[leg]], map.calcn_com[leg])[0] - pelvis_x;
  }
  return legs;
}

void compute_controller_input(const model::ModelSpec& spec, const SensorMap& map,
                              const sim::StepOutputs& out,
                              std::vector<control::MuscleSensors>& muscles,
                              control::ControllerInput& input) {
  const std::size_t n = out.force.size();
  EXO_DEMAND(out.norm_length.size() == n && out.norm_velocity.size() == n, "muscle sensor sizes");
  muscles.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    muscles[i] = {out.force[i], out.norm_length[i], out.norm_velocity[i]};
  input.time = out.time;
  input.muscles = muscles;
  input.legs = compute_leg_inputs(spec, map, out);
  constexpr int kTilt = 0, kKneeR = 4, kKneeL = 7;
  input.pelvis_tilt = {out.observation[kTilt], out.observation[sim::kNumCoords + kTilt]};
  input.knee_angle = {
      control::DofSensors{out.observation[kKneeR], out.observation[sim::kNumCoords + kKneeR]},
      control::DofSensors{out.observation[kKneeL], out.observation[sim::kNumCoords + kKneeL]}};
}

control::ControllerSpec make_controller(const sim::Model& model, control::Gh2010Variant variant) {
  EXO_DEMAND(static_cast<int>(model::muscle_names(model.spec()).size()) == model.num_muscles(),
             "sim muscles = spec muscles");
  return make_controller(model.spec(), model.options(), variant);
}

control::ControllerSpec make_controller(const model::ModelSpec& spec, const sim::SimOptions& options,
                                        control::Gh2010Variant variant) {
  control::ControllerSpec c = control::make_gh2010_spec(model::muscle_names(spec), variant);
  c.control_step = options.control_step;
  return c;
}

std::array<double, sim::kNumCoords> make_offsets(const control::ControllerSpec& controller,
                                                 const control::ReflexGains& gains,
                                                 const std::array<double, sim::kNumCoords>& extra) {
  std::array<double, sim::kNumCoords> off = extra;
  for (const control::CoordinateOffset& o :
       control::initial_state_offsets(controller.layout, gains)) {
    const int s = obs_slot(o.coordinate);
    if (s < 0) throw InputError(o.coordinate + ".offset", "not a coordinate of the model");
    off[static_cast<std::size_t>(s)] += o.offset;
  }
  return off;
}

double RolloutResult::average_speed() const {
  return end_time > 0 ? (final_com_x - initial_com_x) / end_time : 0.0;
}

RolloutResult rollout(const sim::Model& model, const control::ControllerSpec& controller,
                      const control::ReflexGains& gains, const model::InitialState& init,
                      const RolloutOptions& options) {
  EXO_DEMAND(options.duration >= 0 && options.record_every >= 1, "rollout options");
  const std::vector<std::string> names = model::muscle_names(model.spec());
  const long n_steps = std::lround(options.duration / controller.control_step);

  RolloutResult res;
  Recorder recorder(names);
  Walker walker(model);
  WalkerStart start = options.start;
  start.integrator_step_budget = 0;
  if (options.max_integrator_steps_per_control_step > 0)
    start.integrator_step_budget = static_cast<long>(options.max_integrator_steps_per_control_step *
                                                     static_cast<double>(n_steps));
  res.status = walker.reset(controller, gains, init, start);
  res.initial_com_height = walker.initial_com_height();
  res.initial_com_x = walker.initial_com_x();
  res.final_com_x = res.initial_com_x;
  if (res.status != sim::SimStatus::kOk) {
    res.trajectory = recorder.trajectory(0, true, 0);
    return res;
  }
  walker.record(recorder);

  std::array<double, sim::kNumExo> exo{};
  for (long k = 1; k <= n_steps; ++k) {
    if (options.stop && options.stop()) break;
    if (options.exo_command) options.exo_command(walker.outputs(), exo);
    const sim::SimStatus st = walker.step(exo);
    const bool valid =
        st == sim::SimStatus::kOk || st == sim::SimStatus::kFell || walker.budget_exhausted();
    if (valid) {
      res.final_com_x = walker.outputs().com_position[0];
      if (k % options.record_every == 0 || st == sim::SimStatus::kFell)
        walker.record(recorder);
    }
    res.end_time = walker.outputs().time;
    if (st != sim::SimStatus::kOk) {
      res.status = st;
      break;
    }
  }
  res.integrator_steps = walker.integrator_steps();
  res.trajectory = recorder.trajectory(0, res.failed(), res.end_time);
  return res;
}

}  // namespace exo::gait
