// exo-evaluate: the paper's comparison of three conditions, `episodes` rollouts each (10), with the same seeds for
// every condition (the seed of rollout k is derive_seed(stage seed, "episode_<k>"); it draws the initial offsets
// as in training, env/exo_env.h):
//   healthy       the healthy subject under its reflex controller, no exo torque;
//   pathological  the patient under its reflex controller, no exo torque;
//   corrected     the patient with the trained policy's deterministic (mean) action every policy period.
// All three run through the same ExoEnv (zero action = no exo torque, bit-identical to gait::rollout), recorded
// at the policy rate from t = 0 until the duration or a fall. rollouts.h5 holds one group per condition with
// DESIGN.md's episode groups (/healthy/episode_000, ...): every series of gait::Trajectory (q, qdot, grf_r/l,
// trunk_velocity, metabolic_power, excitation, activation, exo_torque, limit_torque, and com_position, ...) with
// units and columns, and the attributes seed, fell, duration (+ status, average_speed). It is written with
// stages::write_episode (io::write_trajectory, the one episode writer) and reads back with
// io::read_trajectories(reader, file, "/healthy").
// rollouts.h5's root attribute `duration` is the evaluation's episode duration: the metrics stage compares every
// rollout over that same window (a fall held to its end). Summary figures: per condition falls, mean speed and
// duration. The distances from the healthy gait are the metrics stage's job alone (one definition of every number).
#include <cmath>
#include <cstdio>

#include "io/checkpoint.h"
#include "gait/walker.h"
#include "pipeline/progress.h"
#include "pipeline/stage.h"
#include "rl/trainer.h"
#include "stages/env_common.h"

namespace {

using namespace exo;

struct Outcome {
  gait::Trajectory trajectory;
  bool fell = false;
  sim::SimStatus status = sim::SimStatus::kOk;
  double duration = 0, speed = 0;
};

std::vector<std::string> muscle_names(const model::ModelSpec& spec) {
  std::vector<std::string> n;
  for (const model::Muscle& m : spec.muscles) n.push_back(m.name);
  return n;
}

Outcome run_episode(const stages::Walking& w, const env::ExoEnvOptions& o, std::uint64_t seed,
                    const rl::SnapshotPolicy* policy) {
  env::ExoEnv e(*w.model, w.controller, w.gains, w.init, o);
  Outcome r;
  r.trajectory = gait::make_trajectory(muscle_names(w.spec));
  std::vector<double> obs = e.reset(seed);
  e.walker().record(r.trajectory);
  Eigen::MatrixXd x(sim::kNumObs, 1), a(sim::kNumExo, 1);
  a.setZero();
  for (;;) {
    if (policy) {
      for (int i = 0; i < sim::kNumObs; ++i) x(i, 0) = obs[i];
      a = policy->act(x);
    }
    const rl::StepResult s = e.step(std::span<const double>(a.data(), sim::kNumExo));
    if (e.end_status() != sim::SimStatus::kNumericalFailure && e.end_status() != sim::SimStatus::kIntegratorFailure)
      e.walker().record(r.trajectory);
    obs = s.observation;
    if (s.terminated || s.truncated) break;
  }
  r.fell = e.end_status() != sim::SimStatus::kOk;
  r.status = e.end_status();
  r.duration = e.walker().outputs().time;
  r.speed = r.duration > 0 ? (e.walker().outputs().com_position[0] - e.walker().initial_com_x()) / r.duration : 0;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  return pipeline::run_stage_main(argc, argv, [](pipeline::StageContext& ctx) {
    const Node& root = ctx.config().root;
    const Node& ev = ctx.section("evaluation");
    env::ExoEnvOptions eo = env::make_env_options(ctx.section("training.env"));
    eo.episode_duration = ev.get_double("duration", 10);
    if (auto err = eo.validate()) ev.fail(*err);
    const int episodes = static_cast<int>(ev.get_int("episodes", 10));
    const std::unique_ptr<stages::Walking> healthy = stages::load_walking(
        root, ctx.config().base_dir, ev.get_string("healthy_subject", "healthy"),
        ctx.input(ev.at("healthy_gains").as_string()));
    const std::unique_ptr<stages::Walking> patient = stages::load_walking(
        root, ctx.config().base_dir, ev.get_string("patient_subject", "patient"),
        ctx.input(ev.at("patient_gains").as_string()));
    const io::CheckpointData ck = io::load_checkpoint(ctx.input(ev.at("policy").as_string()));
    const rl::SnapshotPolicy policy(rl::Snapshot{ck.arrays, ck.texts});

    std::string h5 = "rollouts.h5";
    for (const std::string& o : ctx.spec().outputs)
      if (o.size() > 3 && o.compare(o.size() - 3, 3, ".h5") == 0) h5 = o;
    io::H5Writer w(ctx.output(h5));
    w.set_provenance(ctx.provenance());
    struct Condition {
      const char* name;
      const stages::Walking* walking;
      const rl::SnapshotPolicy* policy;
    };
    const Condition conditions[] = {
        {"healthy", healthy.get(), nullptr}, {"pathological", patient.get(), nullptr},
        {"corrected", patient.get(), &policy}};
    pipeline::Progress progress("exo-evaluate", 3.0 * episodes, "rollouts");
    int done = 0;
    std::string summary;
    for (const Condition& c : conditions) {
      w.create_group(std::string("/") + c.name);
      int falls = 0;
      double speed = 0, time = 0;
      for (int k = 0; k < episodes; ++k) {
        ctx.throw_if_stopped();
        const std::uint64_t seed = gait::episode_seed(ctx.seed(), k);
        const Outcome r = run_episode(*c.walking, eo, seed, c.policy);
        const std::string group = std::string("/") + c.name + "/" + io::episode_group_name(k);
        stages::write_episode(w, group, r.trajectory, seed, r.fell, r.duration);
        w.set_attribute(group, "status", std::string_view(sim::to_string(r.status)));
        w.set_attribute(group, "average_speed", r.speed);
        falls += r.fell ? 1 : 0;
        speed += r.speed;
        time += r.duration;
        progress.update(++done, std::string(c.name) + (r.fell ? " fell" : " ok"));
      }
      ctx.add_figure(std::string(c.name) + "_falls", static_cast<double>(falls));
      ctx.add_figure(std::string(c.name) + "_mean_speed", speed / episodes);
      ctx.add_figure(std::string(c.name) + "_mean_duration", time / episodes);
      char buf[160];
      std::snprintf(buf, sizeof buf, "%s%s %d/%d fell, %.2f s, %.3f m/s", summary.empty() ? "" : "; ", c.name, falls,
                    episodes, time / episodes, speed / episodes);
      summary += buf;
    }
    w.set_attribute("/", "episodes", static_cast<std::int64_t>(episodes));
    w.set_attribute("/", "duration", eo.episode_duration);
    w.set_attribute("/", "conditions", std::string_view("healthy pathological corrected"));
    w.commit();
    progress.finish();
    ctx.set_summary_line(summary);
  });
}
