#include "study/evaluation.h"

#include <span>
#include <stdexcept>

#include "core/conditions.h"
#include "core/error.h"
#include "core/field_io.h"
#include "core/progress.h"
#include "gait/walker.h"
#include "io/hdf5.h"
#include "io/trajectory.h"
#include "gait/recorder.h"

namespace exo::study {

const std::vector<std::string>& evaluation_option_keys() { return declared_keys<EvaluationOptions>(); }

EvaluationOptions make_evaluation_options(const Node& section) {
  EvaluationOptions o;
  read_fields(section, o);
  return o;
}

env::ExoEnvOptions make_evaluation_env_options(const Node& env_section, const EvaluationOptions& o,
                                               const Node& evaluation) {
  return make_evaluation_env_options(env::make_env_options(env_section), o, evaluation);
}

env::ExoEnvOptions make_evaluation_env_options(env::ExoEnvOptions env, const EvaluationOptions& o,
                                               const Node& evaluation) {
  env.episode_duration = o.duration;
  if (auto err = env.validate()) evaluation.fail(*err);
  return env;
}

namespace {

/* the observation indices of the exo's four coordinates (q; qdot is kNumCoords further) */
std::array<int, sim::kNumExo> exo_observation_indices() {
  std::array<int, sim::kNumExo> idx{};
  for (int j = 0; j < sim::kNumExo; ++j)
    for (int i = 0; i < sim::kNumCoords; ++i)
      if (std::string_view(sim::kCoordinateNames[i]) == sim::kExoCoordinateNames[j]) idx[j] = i;
  return idx;
}

/* the action of a rollout's drive at the current state: the policy's mean action, the PD tracker's torques over
   the action scale, or zero */
class DriveStep {
 public:
  DriveStep(const Drive& drive, const env::ExoEnvOptions& o) : drive_(drive) {
    EXO_DEMAND(!(drive.policy && drive.pd_tracking), "a rollout has one drive");
    if (drive.pd_tracking)
      tracker_.emplace(drive.pd_tracking->reference, drive.pd_tracking->gains, o.action_scale);
    scale_ = o.action_scale;
  }

  void act(const env::ExoEnv& e, const std::vector<double>& obs, Eigen::MatrixXd& a, const std::string& label) {
    if (drive_.policy) return policy_act(e, obs, a, label);
    if (!tracker_) return;
    static const std::array<int, sim::kNumExo> idx = exo_observation_indices();
    std::array<double, 4> q{}, qdot{};
    for (int j = 0; j < sim::kNumExo; ++j) {
      q[j] = obs[idx[j]];
      qdot[j] = obs[idx[j] + sim::kNumCoords];
    }
    const sim::StepOutputs& out = e.walker().outputs();
    const double bw = e.walker().model().body_weight();
    const std::array<double, 4> tau = tracker_->torques(out.time, q, qdot, out.grf_r[1] / bw, out.grf_l[1] / bw);
    for (int j = 0; j < sim::kNumExo; ++j) a(j, 0) = tau[j] / scale_;
  }

 private:
  void policy_act(const env::ExoEnv& e, const std::vector<double>& obs, Eigen::MatrixXd& a,
                  const std::string& label) {
    Eigen::MatrixXd x(sim::kNumObs, 1);
    for (int i = 0; i < sim::kNumObs; ++i) x(i, 0) = obs[i];
    a = drive_.policy->act(x);
    if (a.allFinite()) return;
    /* the observation is the environment's last valid one: a non-finite action is the policy's (its checkpoint's
       numbers overflow), named with its rollout and step instead of stepping with it */
    const std::string what = env::non_finite_action_message(std::span<const double>(a.data(), sim::kNumExo),
                                                            e.walker().outputs().time, e.steps() + 1);
    if (x.allFinite())
      throw InputError(drive_.policy->source(), label + ": the policy's " + what + " from a finite observation");
    throw std::runtime_error(label + ": " + what + " from a non-finite observation");
  }

  Drive drive_;
  std::optional<control::PdTracker> tracker_;
  double scale_ = 1;
};

}  // namespace

Rollout run_rollout(const Subject& subject, const env::ExoEnvOptions& o, std::uint64_t seed, const Drive& drive,
                    const std::string& label, const RolloutPerturbation& perturbation) {
  env::ExoEnv e(*subject.model, subject.controller, subject.gains, subject.init, o);
  Rollout r;
  gait::Recorder recorder(model::muscle_names(subject.spec));
  std::vector<double> obs = e.reset(seed);
  if (perturbation.push) e.schedule_push(*perturbation.push);
  e.walker().record(recorder);
  DriveStep step(drive, o);
  Eigen::MatrixXd a(sim::kNumExo, 1);
  a.setZero();
  for (;;) {
    step.act(e, obs, a, label);
    const rl::StepResult s = e.step(std::span<const double>(a.data(), sim::kNumExo));
    if (e.end_status() != sim::SimStatus::kNumericalFailure && e.end_status() != sim::SimStatus::kIntegratorFailure)
      e.walker().record(recorder);
    obs = s.observation;
    if (s.terminated || s.truncated) break;
  }
  r.fell = e.end_status() != sim::SimStatus::kOk;
  r.status = e.end_status();
  r.duration = e.walker().outputs().time;
  r.speed = r.duration > 0 ? (e.walker().outputs().com_position[0] - e.walker().initial_com_x()) / r.duration : 0;
  r.trajectory = recorder.trajectory(seed, r.fell, r.duration);
  r.push_impulse = e.push_impulse();
  r.push_applied_from = e.push_applied_from();
  return r;
}

void check_unseen_by_tuning(const PdTracking& pd, int episodes, std::uint64_t seed, const std::string& file) {
  for (int k = 0; k < episodes; ++k) {
    const std::uint64_t s = gait::episode_seed(seed, k);
    for (std::uint64_t t : pd.tuning_seeds)
      if (s == t)
        throw InputError(file, "the pd_tracking tuning evaluated on rollout " + std::to_string(k) +
                                   "'s seed " + std::to_string(s) +
                                   ": its gains were selected on a reported seed (tune it on other seeds)");
  }
}

std::vector<Condition> conditions_with(const Drives& drives) {
  std::vector<Condition> out;
  for (const Condition& c : kConditionTable) {
    if (c.drive == ConditionDrive::kPolicy && !drives.policy) continue;
    if (c.drive == ConditionDrive::kPdTracking && !drives.pd_tracking) continue;
    out.push_back(c);
  }
  return out;
}

Drive drive_of(const Condition& condition, const Drives& drives) {
  switch (condition.drive) {
    case ConditionDrive::kNone: return {};
    case ConditionDrive::kPolicy: return Drive(drives.policy);
    case ConditionDrive::kPdTracking: return Drive(drives.pd_tracking);
  }
  return {};
}

std::vector<ConditionSummary> run_evaluation(const Subject& healthy, const Subject& patient, const Drives& drives,
                                             const env::ExoEnvOptions& env,
                                             int episodes, std::uint64_t seed, const std::string& path,
                                             const io::Provenance& provenance, const std::function<bool()>& stop) {
  io::H5Writer w(path);
  w.set_provenance(provenance);
  const std::vector<Condition> conditions = conditions_with(drives);
  Progress progress("exo-evaluate", static_cast<double>(conditions.size()) * episodes, "rollouts");
  int done = 0;
  std::vector<ConditionSummary> out;
  std::string names;
  for (const Condition& condition : conditions) {
    const std::string name = condition.name;
    const Subject& subject = condition.subject == ConditionSubject::kHealthy ? healthy : patient;
    const Drive drive = drive_of(condition, drives);
    names += (names.empty() ? "" : " ") + name;
    w.create_group("/" + name);
    ConditionSummary cs;
    cs.name = name;
    double speed = 0, time = 0;
    for (int k = 0; k < episodes; ++k) {
      if (stop && stop()) throw StopRequested();
      const std::uint64_t episode_seed = gait::episode_seed(seed, k);
      const Rollout r = run_rollout(subject, env, episode_seed, drive, name + " rollout " + std::to_string(k));
      const std::string group = "/" + name + "/" + io::episode_group_name(k);
      io::write_trajectory(w, group, r.trajectory);
      w.set_attribute(group, "status", std::string_view(sim::to_string(r.status)));
      w.set_attribute(group, "average_speed", r.speed);
      cs.falls += r.fell ? 1 : 0;
      speed += r.speed;
      time += r.duration;
      progress.update(++done, name + (r.fell ? " fell" : " ok"));
    }
    cs.mean_speed = speed / episodes;
    cs.mean_duration = time / episodes;
    out.push_back(cs);
  }
  w.set_attribute("/", "episodes", static_cast<std::int64_t>(episodes));
  w.set_attribute("/", "duration", env.episode_duration);
  w.set_attribute("/", "conditions", std::string_view(names));
  w.commit();
  progress.finish();
  return out;
}

}  // namespace exo::study
