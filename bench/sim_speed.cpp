// bench_sim_speed: real-time factor of the H0914v3 Simbody model on one core, per integrator and
// step, with the accuracy against a tight-tolerance reference run (RungeKuttaMerson, accuracy
// 1e-8), and the cost of one derivative evaluation with parts of the model switched off (what
// limits the step and the per-step cost).
//
//   bench_sim_speed [--model data/models/h0914v3.yaml] [--scenarios fall,stand,walk] [--par f.par]
//   [--repeat 3]
//                   [--quick]
//
// Scenarios: "walk" = the GH2010v12 reflex controller (src/control) with
// data/params/gh2010_init.par (SCONE's Hyfydy-optimised gains, not re-tuned for this engine),
// InitStateGait10 + the .par offsets, 10 s or until it falls; "fall" = InitStateGait10 (0.2 BW
// initial load), all excitations 0.05, until the COM drops below 0.85 × its initial height (or 3
// s); "stand" = the standing posture and constant per-muscle activations of tests/sim SimStanding,
// 1 BW initial load, 2.5 s (it sways but stays up). Accuracy = RMS over control steps and the 9
// coordinates [rad | m] of q − q_ref over the part both runs have, plus the difference in the time
// at which the run fell.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <functional>
#include <string>
#include <vector>

#include "control/gh2010.h"
#include "control/parameters.h"
#include "core/error.h"
#include "gait/closed_loop.h"
#include "io/par.h"
#include "io/yaml.h"
#include "model/model_spec.h"
#include "sim/sim.h"

namespace {

using exo::sim::IntegratorKind;
using exo::sim::kNumCoords;

/* The GH2010v12 reflex controller (src/control) with a .par file's gains, driving the model. */
struct Walker {
  exo::control::ControllerSpec spec;
  exo::control::ReflexGains gains;
  std::array<double, kNumCoords> offsets{};
  const exo::model::ModelSpec* model = nullptr;
  exo::gait::SensorMap map;
};

struct Scenario {
  std::string name;
  exo::sim::Pose pose;
  double excitation = 0.05;
  double seconds = 3;
  double initial_load = 0.2;
  std::vector<double>
      activations;  ///< per muscle (constant excitations = activations); empty: `excitation`.
  const Walker* walker = nullptr;  ///< reflex-controlled when set.
};

struct Run {
  double wall = 0;
  double sim_time = 0;
  long steps = 0;
  long evals = 0;
  exo::sim::SimStatus status = exo::sim::SimStatus::kOk;
  std::vector<double> q;  // per control step, 9 values
  double mean_grf_last = 0;
};

/* Thread CPU time [s]: the build machines are shared (load 3-6 on 2 cores), so wall time
   over-states the cost; on an idle core wall = CPU. */
double now() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

Run run_once(const exo::sim::Model& model, const Scenario& sc,
             const std::function<void(const exo::sim::SimData&)>& each_step = {}) {
  exo::sim::SimData d(model);
  exo::sim::ResetOptions ro;
  ro.initial_load = sc.initial_load;
  ro.equilibration_activation = sc.excitation;
  ro.activations = sc.activations;
  Run r;
  const double t0 = now();
  const int n = model.num_muscles();
  std::vector<double> u =
      sc.activations.empty() ? std::vector<double>(n, sc.excitation) : sc.activations;
  std::vector<exo::control::MuscleSensors> ms;
  exo::control::ControllerInput cin;
  exo::control::ReflexState rs;
  auto make_input = [&](const exo::sim::StepOutputs& o) -> const exo::control::ControllerInput& {
    exo::gait::compute_controller_input(*sc.walker->model, sc.walker->map, o, ms, cin);
    return cin;
  };
  if (sc.walker) {
    ro.offsets = sc.walker->offsets;
    /* SCONE's start: fibres at 0.05, the controller at t = 0, fibres re-equilibrated at its
     * excitations. */
    exo::sim::reset(d, sc.pose, ro);
    rs = exo::control::make_reflex_state(sc.walker->spec);
    exo::control::compute_excitations(sc.walker->spec, sc.walker->gains, make_input(d.outputs()),
                                      rs, u);
    ro.activations = u;
  }
  exo::sim::reset(d, sc.pose, ro);
  std::vector<double> exo(exo::sim::kNumExo, 0.0);
  const long n_steps = std::lround(sc.seconds / model.options().control_step);
  double grf_sum = 0;
  int grf_n = 0;
  for (long k = 0; k < n_steps; ++k) {
    r.status = exo::sim::step(d, u, exo);
    if (r.status != exo::sim::SimStatus::kOk && r.status != exo::sim::SimStatus::kFell) break;
    const auto& o = d.outputs();
    r.q.insert(r.q.end(), o.observation.begin(), o.observation.begin() + kNumCoords);
    if (sc.walker && r.status == exo::sim::SimStatus::kOk)
      exo::control::compute_excitations(sc.walker->spec, sc.walker->gains, make_input(o), rs, u);
    if (k >= n_steps - 40) grf_sum += o.grf_r[1] + o.grf_l[1], ++grf_n;
    if (each_step) each_step(d);
    if (r.status == exo::sim::SimStatus::kFell) break;
  }
  r.wall = now() - t0;
  r.sim_time = d.time();
  r.steps = d.num_steps();
  r.evals = d.num_evaluations();
  r.mean_grf_last = grf_n ? grf_sum / grf_n / model.body_weight() : 0;
  return r;
}

Run run_best(const exo::sim::Model& model, const Scenario& sc, int repeat) {
  Run best;
  for (int i = 0; i < repeat; ++i) {
    Run r = run_once(model, sc);
    if (i == 0 || r.wall < best.wall) best = std::move(r);
  }
  return best;
}

/* RMS of q − q_ref over the first `seconds` (all common control steps when <= 0). */
double rms_error(const Run& a, const Run& ref, double seconds = 0) {
  std::size_t n = std::min(a.q.size(), ref.q.size());
  if (seconds > 0)
    n = std::min(n, static_cast<std::size_t>(std::lround(seconds / 0.005)) * kNumCoords);
  if (n == 0) return NAN;
  double s = 0;
  for (std::size_t i = 0; i < n; ++i) s += (a.q[i] - ref.q[i]) * (a.q[i] - ref.q[i]);
  return std::sqrt(s / static_cast<double>(n));
}

struct Config {
  const char* label;
  IntegratorKind kind;
  double accuracy;
  double fixed_step;
};

}  // namespace

int main(int argc, char** argv) {
  std::string model_path = EXO_SOURCE_DIR "/data/models/h0914v3.yaml";
  std::string scenarios = "fall,stand,walk";
  std::string par_path = EXO_SOURCE_DIR "/data/params/gh2010_init.par";
  int repeat = 3;
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--model" && i + 1 < argc)
      model_path = argv[++i];
    else if (a == "--scenarios" && i + 1 < argc)
      scenarios = argv[++i];
    else if (a == "--repeat" && i + 1 < argc)
      repeat = std::max(1, std::atoi(argv[++i]));
    else if (a == "--quick")
      quick = true;
    else if (a == "--par" && i + 1 < argc)
      par_path = argv[++i];
    else {
      std::fprintf(stderr,
                   "usage: bench_sim_speed [--model f.yaml] [--scenarios fall,stand,walk] [--par "
                   "gains.par] [--repeat n] "
                   "[--quick]\n");
      return 2;
    }
  }
  exo::model::ModelSpec spec;
  try {
    spec = exo::model::make_model_spec(exo::io::load_yaml_file(model_path));
  } catch (const exo::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  std::vector<Scenario> scs;
  if (scenarios.find("fall") != std::string::npos) {
    Scenario s;
    s.name = "fall";
    s.pose = exo::sim::make_pose(spec, *exo::model::find_initial_state(spec, "InitStateGait10"));
    scs.push_back(s);
  }
  if (scenarios.find("stand") != std::string::npos) {
    /* The standing posture and per-muscle activations of tests/sim (SimStanding): stays up for ~3
     * s. */
    Scenario s;
    s.name = "stand";
    s.pose.q[0] = -0.134;
    s.pose.q[2] = 1.0;
    s.pose.q[3] = s.pose.q[6] = 0.1545;
    s.pose.q[4] = s.pose.q[7] = -0.0962;
    s.pose.q[5] = s.pose.q[8] = -0.0049;
    const double per_leg[7] = {0.0573, 0.1522, 0.2359, 0.1730, 0.0669, 0.0251, 0.1570};
    for (int i = 0; i < 14; ++i) s.activations.push_back(per_leg[i % 7]);
    s.initial_load = 1.0;
    s.seconds = 2.5;
    scs.push_back(s);
  }
  Walker walker;
  if (scenarios.find("walk") != std::string::npos) {
    try {
      std::vector<std::string> names;
      for (const auto& m : spec.muscles) names.push_back(m.name);
      walker.spec = exo::control::make_gh2010v12_spec(names);
      std::vector<exo::control::ParamValue> values;
      for (const auto& e : exo::io::load_par_file(par_path))
        values.push_back({e.name, e.best, e.mark});
      walker.gains = exo::control::make_gains(walker.spec.layout, values, par_path);
      walker.offsets = exo::gait::make_offsets(walker.spec, walker.gains);
      walker.model = &spec;
      walker.map = exo::gait::make_sensor_map(spec, exo::sim::Model(spec).body_weight());
    } catch (const exo::InputError& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 2;
    }
    Scenario s;
    s.name = "walk";
    s.pose = exo::sim::make_pose(spec, *exo::model::find_initial_state(spec, "InitStateGait10"));
    s.seconds = 10;
    s.walker = &walker;
    scs.push_back(s);
  }
  std::vector<Config> configs = {
      {"SemiExplicitEuler2 acc 1e-2", IntegratorKind::kSemiExplicitEuler2, 1e-2, 0},
      {"SemiExplicitEuler2 acc 3e-3", IntegratorKind::kSemiExplicitEuler2, 3e-3, 0},
      {"SemiExplicitEuler2 acc 1e-3", IntegratorKind::kSemiExplicitEuler2, 1e-3, 0},
      {"SemiExplicitEuler2 acc 1e-4", IntegratorKind::kSemiExplicitEuler2, 1e-4, 0},
      {"SemiExplicitEuler h 1e-4", IntegratorKind::kSemiExplicitEuler, 0, 1e-4},
      {"SemiExplicitEuler h 2.5e-4", IntegratorKind::kSemiExplicitEuler, 0, 2.5e-4},
      {"SemiExplicitEuler h 5e-4", IntegratorKind::kSemiExplicitEuler, 0, 5e-4},
      {"SemiExplicitEuler h 1e-3", IntegratorKind::kSemiExplicitEuler, 0, 1e-3},
      {"SymplecticEuler h 2.5e-4", IntegratorKind::kSymplecticEuler, 0, 2.5e-4},
      {"SymplecticEuler h 4.17e-4", IntegratorKind::kSymplecticEuler, 0, 0.005 / 12},
      {"SymplecticEuler h 5e-4", IntegratorKind::kSymplecticEuler, 0, 5e-4},
      {"SemiImplicitEuler h 5e-4", IntegratorKind::kSemiImplicitEuler, 0, 5e-4},
      {"SemiImplicitEuler h 1e-3", IntegratorKind::kSemiImplicitEuler, 0, 1e-3},
      {"SemiImplicitEuler h 1.25e-3", IntegratorKind::kSemiImplicitEuler, 0, 1.25e-3},
      {"SemiImplicitEuler h 2.5e-3", IntegratorKind::kSemiImplicitEuler, 0, 2.5e-3},
      {"RungeKutta3 acc 1e-2", IntegratorKind::kRungeKutta3, 1e-2, 0},
      {"RungeKutta3 acc 1e-3", IntegratorKind::kRungeKutta3, 1e-3, 0},
      {"RungeKuttaMerson acc 1e-3", IntegratorKind::kRungeKuttaMerson, 1e-3, 0},
      {"RungeKuttaMerson acc 1e-5", IntegratorKind::kRungeKuttaMerson, 1e-5, 0},
  };
  if (quick)  // SemiExplicitEuler2 1e-3, Simbody's fixed 2.5e-4, our loops at 2.5e-4 and 1e-3
    configs = {configs[2], configs[5], configs[8], configs[12]};

  std::printf(
      "bench_sim_speed: H0914v3, 14 muscles, 4 contact spheres, control step 5 ms, one thread;\n"
      "RTF = simulated time / thread CPU time (best of --repeat runs)\n");
  std::printf(
      "reference: RungeKuttaMerson accuracy 1e-8; error = RMS(q - q_ref) over common control steps "
      "[rad|m]\n\n");
  for (const Scenario& sc : scs) {
    exo::sim::SimOptions ref_opt;
    ref_opt.integrator = IntegratorKind::kRungeKuttaMerson;
    ref_opt.accuracy = 1e-8;
    exo::sim::Model ref_model(spec, ref_opt);
    const Run ref = run_once(ref_model, sc);
    std::printf(
        "scenario %s: reference ran %.3f s (%s), pelvis_tx %.3f m, %ld steps, %ld evals, cpu %.2f "
        "s; mean "
        "vertical GRF over the last 0.2 s %.4f BW\n",
        sc.name.c_str(), ref.sim_time, exo::sim::to_string(ref.status),
        ref.q.empty() ? NAN : ref.q[ref.q.size() - kNumCoords + 1], ref.steps, ref.evals, ref.wall,
        ref.mean_grf_last);
    std::printf("  %-30s %7s %8s %6s %8s %8s %8s %9s %9s %8s %7s  %s\n", "integrator", "sim[s]",
                "cpu[s]", "RTF", "steps/s", "evals/s", "us/eval", "rms err", "rms 1s", "dt_fall",
                "dist[m]", "status");
    for (const Config& c : configs) {
      exo::sim::SimOptions o;
      o.integrator = c.kind;
      if (c.accuracy > 0) o.accuracy = c.accuracy;
      if (c.fixed_step > 0) o.fixed_step = c.fixed_step;
      exo::sim::Model m(spec, o);
      const Run r = run_best(m, sc, repeat);
      const double dt_fall =
          (r.status == exo::sim::SimStatus::kFell && ref.status == exo::sim::SimStatus::kFell)
              ? r.sim_time - ref.sim_time
              : NAN;
      const double dist = r.q.empty() ? NAN : r.q[r.q.size() - kNumCoords + 1];
      std::printf("  %-30s %7.3f %8.4f %6.1f %8.0f %8.0f %8.2f %9.2e %9.2e %8.3f %7.3f  %s\n",
                  c.label, r.sim_time, r.wall, r.sim_time / r.wall, r.steps / r.sim_time,
                  r.evals / r.sim_time, 1e6 * r.wall / r.evals, rms_error(r, ref),
                  rms_error(r, ref, 1.0), dt_fall, dist, exo::sim::to_string(r.status));
    }
    std::printf("\n");
  }

  /* What bounds the explicit step: the eigenvalues of M⁻¹·D (the contact and limit damping) along
     the reference walk; explicit (symplectic) Euler needs h < 2/|λ| for a real λ < 0. */
  for (const Scenario& sc : scs) {
    if (sc.name != "walk") continue;
    exo::sim::SimOptions o;
    o.integrator = IntegratorKind::kRungeKuttaMerson;
    o.accuracy = 1e-6;
    exo::sim::Model m(spec, o);
    double stiffest = 0, sum = 0;
    int count = 0, k = 0;
    run_once(m, sc, [&](const exo::sim::SimData& d) {
      if (++k % 10) return;  // every 50 ms
      const exo::sim::Linearization l = exo::sim::linearize(d);
      using Mat = Eigen::Matrix<double, kNumCoords, kNumCoords, Eigen::RowMajor>;
      const Mat M = Eigen::Map<const Mat>(l.mass_matrix.data());
      const Mat D = Eigen::Map<const Mat>(l.damping.data());
      const Mat A = M.ldlt().solve(D);
      const double lam = A.eigenvalues().cwiseAbs().maxCoeff();
      stiffest = std::max(stiffest, lam);
      sum += lam;
      ++count;
    });
    std::printf(
        "walk, what bounds the explicit step: |λ| of M⁻¹·(∂f/∂u of contact + limits) every 50 ms "
        "of the RKM 1e-6 walk: mean %.0f /s, max %.0f /s → explicit Euler stable below h = 2/|λ| "
        "= %.2e s (taken implicitly by SemiImplicitEuler)\n\n",
        count ? sum / count : 0.0, stiffest, stiffest > 0 ? 2 / stiffest : 0.0);
  }

  /* Cost of one derivative evaluation with parts switched off. */
  std::printf(
      "cost of one derivative evaluation (realize Position..Acceleration), InitStateGait10, best "
      "of 5 x 20000:\n");
  struct Part {
    const char* label;
    bool muscles, contact, limits;
  };
  const Part parts[] = {{"full model", true, true, true},
                        {"no muscles", false, true, true},
                        {"no contact", true, false, true},
                        {"no limits", true, true, false},
                        {"bare multibody + gravity", false, false, false}};
  const exo::sim::Pose pose =
      exo::sim::make_pose(spec, *exo::model::find_initial_state(spec, "InitStateGait10"));
  for (const Part& p : parts) {
    exo::sim::SimOptions o;
    o.muscles = p.muscles;
    o.contact = p.contact;
    o.knee_limits = p.limits;
    exo::sim::Model m(spec, o);
    exo::sim::SimData d(m);
    exo::sim::reset(d, pose);
    double best = 1e9, sink = 0;
    for (int rep = 0; rep < 5; ++rep) {
      const double t0 = now();
      for (int i = 0; i < 20000; ++i) sink += exo::sim::evaluate_derivatives(d);
      best = std::min(best, (now() - t0) / 20000);
    }
    std::printf("  %-28s %7.2f us   (checksum %.3g)\n", p.label, 1e6 * best, sink);
  }
  /* What limits the step: the fixed-step SemiExplicitEuler stand (2.5 s) at growing h, with the
     contact stiffness, the friction transition velocity or the fibre damping changed one at a time.
   */
  for (const Scenario& sc : scs) {
    if (sc.name != "stand") continue;
    std::printf(
        "\nstability of fixed-step SemiExplicitEuler, stand scenario (status at the end or where "
        "it stopped; fell = a different motion, numerical_failure = blow-up):\n");
    struct Variant {
      const char* label;
      double E, vt, damping;
    };
    const Variant variants[] = {{"model as is", 1, 1, 1},
                                {"contact stiffness E / 4", 0.25, 1, 1},
                                {"friction v_t x 4", 1, 4, 1},
                                {"fibre damping x 3", 1, 1, 3}};
    for (const Variant& v : variants) {
      exo::model::ModelSpec vs = spec;
      vs.contact.material.stiffness *= v.E;
      vs.contact.material.transition_velocity *= v.vt;
      for (auto& mu : vs.muscles) mu.fiber_damping *= v.damping;
      std::printf("  %-26s", v.label);
      for (double h : {5e-4, 1e-3, 2.5e-3, 5e-3}) {
        exo::sim::SimOptions o;
        o.integrator = IntegratorKind::kSemiExplicitEuler;
        o.fixed_step = h;
        exo::sim::Model m(vs, o);
        const Run r = run_once(m, sc);
        std::printf("  h=%.1e: %s@%.2fs", h, exo::sim::to_string(r.status), r.sim_time);
      }
      std::printf("\n");
    }
  }
  return 0;
}
