// exo-sim: simulate the H0914v3 model (src/sim) for T seconds with constant excitations and exo
// torques, write the trajectory (HDF5, DESIGN.md layout; OpenSim .sto) and print a JSON summary;
// or, with --muscles, print each muscle's MTU length and moment arms at a pose. Bad input: a
// message naming the file/key/value, exit 2.
//
//   exo-sim --model data/models/h0914v3.yaml --seconds 2 --excitation 0.05 --out t.h5 --sto t.sto
//   exo-sim --excitation all=0.05,vasti=0.3 --exo knee_angle_r=20 --subject patient.yaml
//   exo-sim --par data/params/gh2010_init.par --seconds 10 --out walk.h5   (reflex controller)
//   exo-sim --pose hip_flexion_r=0.5,knee_angle_r=-0.5 --muscles
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <optional>
#include <string>
#include <vector>

#include "control/gh2010.h"
#include "control/parameters.h"
#include "core/cli.h"
#include "core/error.h"
#include "core/node.h"
#include "gait/closed_loop.h"
#include "gait/recorder.h"
#include "gait/walker.h"
#include "io/atomic_file.h"
#include "io/hash.h"
#include "io/hdf5.h"
#include "io/json.h"
#include "io/provenance.h"
#include "io/sto.h"
#include "io/trajectory.h"
#include "io/yaml.h"
#include "model/model_spec.h"
#include "sim/sim.h"
#include "study/episodes.h"
#include "study/subject.h"

namespace {

using exo::InputError;
using exo::sim::kNumCoords;
using exo::sim::kNumExo;

constexpr const char* kUsage =
    "exo-sim: simulate the model once (constant excitations or, with --par, the reflex loop); --muscles: geometry\n"
    "usage: exo-sim [--model FILE.yaml] [--seconds T] [--excitation E | NAME=E,...] [--exo "
    "COORD=TAU,...]\n"
    "               [--initial-state NAME] [--initial-load BW] [--activation A]\n"
    "               [--subject NAME (from --config pipeline.yaml's subjects) | --subject "
    "FILE.yaml]\n"
    "               [--integrator "
    "semi_explicit_euler2|semi_explicit_euler|runge_kutta_merson|runge_kutta3|symplectic_euler|"
    "semi_implicit_euler]\n"
    "               [--accuracy A] [--fixed-step H] [--control-step H] [--exo-limit NM] "
    "[--hip-ankle-limits]\n"
    "               [--par|--params GAINS.par [--variant auto|v12|v11|v9] (GH2010 reflex controller instead of constant "
    "excitations)]\n"
    "               [--out traj.h5] [--sto traj.sto]\n"
    "       exo-sim [--model FILE.yaml] --pose COORD=VALUE,... --muscles\n";

using exo::cli::parse_assignments;
using exo::cli::parse_number;

int coordinate_slot(const std::string& key, const std::string& name) {
  for (int i = 0; i < kNumCoords; ++i)
    if (name == exo::sim::kCoordinateNames[i]) return i;
  throw InputError(key, "unknown coordinate \"" + name + "\"");
}

struct Args {
  std::string model = "data/models/h0914v3.yaml";
  double seconds = 1;
  std::string excitation = "0.05";
  std::string exo;
  std::string initial_state = "InitStateGait10";
  std::string variant = "auto";       ///< --variant: the ControllerGH2010 variant of --params (auto: by its names)
  bool initial_state_given = false;  ///< else, with --params, the config's controller.initial_state
  double initial_load = 0.2;
  double activation = 0.05;
  std::string subject;
  std::string config = "pipeline.yaml";
  std::string par;
  std::string out, sto;
  std::string pose;
  bool muscles = false;
  exo::sim::SimOptions sim;
};

Args parse_args(int argc, char** argv) {
  Args a;
  auto value = [&](int& i) -> std::string {
    if (i + 1 >= argc) throw InputError(argv[i], "expected a value after it");
    return argv[++i];
  };
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--model")
      a.model = value(i);
    else if (k == "--seconds")
      a.seconds = parse_number(k, value(i));
    else if (k == "--excitation")
      a.excitation = value(i);
    else if (k == "--exo")
      a.exo = value(i);
    else if (k == "--initial-state")
      a.initial_state = value(i), a.initial_state_given = true;
    else if (k == "--initial-load")
      a.initial_load = parse_number(k, value(i));
    else if (k == "--activation")
      a.activation = parse_number(k, value(i));
    else if (k == "--subject")
      a.subject = value(i);
    else if (k == "--variant")
      a.variant = value(i);
    else if (k == "--par" || k == "--params")
      a.par = value(i);
    else if (k == "--config")
      a.config = value(i);
    else if (k == "--out")
      a.out = value(i);
    else if (k == "--sto")
      a.sto = value(i);
    else if (k == "--pose")
      a.pose = value(i);
    else if (k == "--muscles")
      a.muscles = true;
    else if (k == "--accuracy")
      a.sim.accuracy = parse_number(k, value(i));
    else if (k == "--fixed-step")
      a.sim.fixed_step = parse_number(k, value(i));
    else if (k == "--control-step")
      a.sim.control_step = parse_number(k, value(i));
    else if (k == "--exo-limit")
      a.sim.exo_torque_limit = parse_number(k, value(i));
    else if (k == "--hip-ankle-limits")
      a.sim.hip_ankle_limits = true;
    else if (k == "--integrator") {
      const std::string v = value(i);
      const auto kind = exo::sim::find_integrator_kind(v);
      if (!kind)
        throw InputError(k,
                         "expected " + exo::sim::integrator_kind_names() + ", got \"" + v + "\"");
      a.sim.integrator = *kind;
    } else if (k == "--help" || k == "-h") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    } else {
      throw InputError(k, "unknown option");
    }
  }
  if (!(a.seconds > 0 && a.seconds <= 1e5))
    throw InputError("--seconds", "expected a duration in (0, 1e5] s");
  if (auto err = a.sim.validate()) throw InputError("options", *err);
  return a;
}

int print_geometry(const exo::model::ModelSpec& spec, const Args& a) {
  exo::sim::SimOptions o = a.sim;
  exo::sim::Model model(spec, o);
  std::array<double, kNumCoords> q{};
  for (int i = 0; i < kNumCoords; ++i) {
    const int ci = exo::model::find_coordinate_index(spec, exo::sim::kCoordinateNames[i]);
    if (ci >= 0) q[i] = spec.coordinates[ci].default_value;
  }
  if (!a.pose.empty())
    for (const auto& [name, v] : parse_assignments("--pose", a.pose))
      q[coordinate_slot("--pose", name)] = v;
  const exo::sim::MuscleGeometry g = exo::sim::muscle_geometry(model, q);
  using exo::number_node;
  using exo::string_node;
  exo::Node out = exo::Node::make_map({}, "");
  exo::Node pose = exo::Node::make_map({}, "");
  for (int i = 0; i < kNumCoords; ++i) pose.set(exo::sim::kCoordinateNames[i], number_node(q[i]));
  out.set("pose", pose);
  exo::Node units = exo::Node::make_map({}, "");
  units.set("mtu_length", string_node("m"));
  units.set("moment_arms", string_node("m (r = -dL/dq)"));
  out.set("units", units);
  exo::Node muscles = exo::Node::make_sequence({}, "");
  for (const auto& e : g.muscles) {
    exo::Node m = exo::Node::make_map({}, "");
    m.set("name", string_node(e.muscle));
    m.set("mtu_length", number_node(e.mtu_length));
    exo::Node arms = exo::Node::make_map({}, "");
    for (std::size_t k = 0; k < e.coordinates.size(); ++k) arms.set(e.coordinates[k], number_node(e.moment_arms[k]));
    m.set("moment_arms", arms);
    muscles.push_back(m);
  }
  out.set("muscles", muscles);
  std::printf("%s\n", exo::io::to_json(out, 2).c_str());
  return 0;
}

/* --subject names a YAML file (else: a subject of the pipeline config's `subjects`). */
bool is_subject_file(const std::string& subject) {
  return subject.find(".yaml") != std::string::npos || subject.find(".yml") != std::string::npos;
}

int simulate(const exo::model::ModelSpec& spec, const Args& a, const std::string& model_text_hash) {
  const exo::model::InitialState* init = exo::model::find_initial_state(spec, a.initial_state);
  if (!init)
    throw InputError("--initial-state",
                     "no initial state \"" + a.initial_state + "\" in " + a.model);
  const int n = static_cast<int>(spec.muscles.size());
  std::vector<double> u(n, 0.01);
  for (const auto& [name, v] : parse_assignments("--excitation", a.excitation)) {
    bool hit = false;
    for (int i = 0; i < n; ++i)
      if (exo::model::muscle_matches(name, spec.muscles[i])) u[i] = v, hit = true;
    if (!hit) throw InputError("--excitation", "\"" + name + "\" matches no muscle");
    if (!(v >= 0 && v <= 1))
      throw InputError("--excitation " + name, "expected a value in [0, 1], got " + std::to_string(v));
  }
  std::array<double, kNumExo> cmd{};
  if (!a.exo.empty())
    for (const auto& [name, v] : parse_assignments("--exo", a.exo)) {
      int slot = -1;
      for (int e = 0; e < kNumExo; ++e)
        if (name == exo::sim::kExoCoordinateNames[e]) slot = e;
      if (slot < 0)
        throw InputError(
            "--exo",
            "expected hip_flexion_r|knee_angle_r|hip_flexion_l|knee_angle_l, got \"" + name + "\"");
      cmd[slot] = v;
    }
  exo::sim::ResetOptions ro;
  ro.initial_load = a.initial_load;
  ro.equilibration_activation = a.activation;
  const auto start_time = exo::io::utc_now_iso8601();
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  exo::sim::Model model(spec, a.sim);
  /* Optional reflex controller: the one the stages use (gait::make_controller), gains through study::load_gains. */
  std::optional<exo::control::ControllerSpec> cspec;
  exo::control::ReflexGains gains;
  if (!a.par.empty()) {
    cspec = exo::gait::make_controller(model, exo::study::gains_variant(a.variant, a.par));
    gains = exo::study::load_gains(cspec->layout, a.par);
  }
  /* constant excitations drive SimData directly; with --params the reflex loop is gait::Walker, the
     same closed loop as exo-walk, the tuner, the expert data and the exo environment */
  std::optional<exo::sim::SimData> plain;
  std::optional<exo::gait::Walker> walker;
  exo::sim::SimStatus st;
  if (cspec) {
    walker.emplace(model);
    exo::gait::WalkerStart ws;
    ws.initial_load = a.initial_load;
    ws.equilibration_activation = a.activation;
    st = walker->reset(*cspec, gains, *init, ws);
  } else {
    plain.emplace(model);
    st = exo::sim::reset(*plain, exo::sim::make_pose(spec, *init), ro);
  }
  const exo::sim::SimData& data = walker ? walker->sim_data() : *plain;
  /* one recorder for both loops: the walker records its own excitations and gait states, the constant-excitation
     loop the held excitations; `details` adds cop_r/l, fiber_length and muscle_metabolic_power */
  exo::gait::Recorder rec(exo::model::muscle_names(spec), true);
  const exo::gait::SensorMap map = exo::gait::make_sensor_map(spec, model.body_weight());
  auto record = [&] {
    if (walker) {
      walker->record(rec);
    } else {
      const exo::sim::StepOutputs& o = data.outputs();
      rec.append(o, exo::gait::compute_foot_x(spec, map, o), o.excitation, nullptr);
    }
  };
  record();
  const double x0 = data.outputs().com_position[0];
  const long n_steps = std::lround(a.seconds / a.sim.control_step);
  for (long k = 0; k < n_steps && st == exo::sim::SimStatus::kOk; ++k) {
    st = walker ? walker->step(cmd) : exo::sim::step(*plain, u, cmd);
    if (st == exo::sim::SimStatus::kOk || st == exo::sim::SimStatus::kFell) record();
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  const double sim_time = data.time();
  const bool fell = st == exo::sim::SimStatus::kFell;
  const exo::Trajectory e = rec.trajectory(0, fell, sim_time);

  using exo::number_node;
  using exo::string_node;
  exo::Node config = exo::Node::make_map({}, "");
  config.set("model", string_node(a.model));
  config.set("seconds", number_node(a.seconds));
  config.set("excitation", string_node(a.excitation));
  config.set("exo", string_node(a.exo));
  config.set("initial_state", string_node(a.initial_state));
  config.set("initial_load", number_node(a.initial_load));
  config.set("activation", number_node(a.activation));
  config.set("subject", string_node(a.subject));
  config.set("par", string_node(a.par));
  config.set("integrator", string_node(exo::sim::to_string(a.sim.integrator)));
  config.set("accuracy", number_node(a.sim.accuracy));
  config.set("fixed_step", number_node(a.sim.fixed_step));
  config.set("control_step", number_node(a.sim.control_step));
  const std::string config_json = exo::io::to_json(config);
  if (!a.out.empty()) {
    exo::io::H5Writer w(a.out);
    exo::io::Provenance p;
    p.stage = "exo-sim";
    p.config_hash = exo::io::sha256_hex(config_json);
    p.input_hashes.emplace_back(a.model, model_text_hash);
    if (!a.subject.empty()) {
      /* a subject file is an input; a subject named from the pipeline config makes the config one */
      if (is_subject_file(a.subject))
        p.input_hashes.emplace_back(a.subject, exo::io::sha256_file(a.subject));
      else
        p.input_hashes.emplace_back(a.config, exo::io::sha256_file(a.config));
    }
    if (!a.par.empty()) p.input_hashes.emplace_back(a.par, exo::io::sha256_file(a.par));
    p.git_revision = exo::io::git_revision(EXO_SOURCE_DIR);
    p.executable_hash = exo::io::executable_hash();
    p.program_version = exo::io::program_version();
    p.start_time = start_time;
    p.config_yaml = config_json + "\n";  // JSON is valid YAML
    w.set_provenance(p);
    exo::io::write_trajectory(w, "/episode_000", e);
    w.set_attribute("/episode_000", "status", exo::sim::to_string(st));
    w.commit();
  }
  if (!a.sto.empty()) exo::io::save_sto(a.sto, exo::study::make_sto(spec, e, "exo-sim"));
  const auto& o = data.outputs();
  exo::Node out = exo::Node::make_map({}, "");
  out.set("simulated_time", number_node(sim_time));
  out.set("wall_time", number_node(wall));
  out.set("real_time_factor", number_node(sim_time / wall));
  out.set("cpu_time", number_node(cpu));
  out.set("cpu_real_time_factor", number_node(sim_time / cpu));
  out.set("average_speed", number_node(e.samples() > 1 && sim_time > 0 ? (o.com_position[0] - x0) / sim_time : 0.0));
  out.set("fell", exo::bool_node(fell));
  out.set("status", string_node(exo::sim::to_string(st)));
  out.set("integrator", string_node(exo::sim::to_string(a.sim.integrator)));
  out.set("integrator_steps", number_node(static_cast<double>(data.num_steps())));
  out.set("evaluations", number_node(static_cast<double>(data.num_evaluations())));
  exo::Node final_state = exo::Node::make_map({}, "");
  exo::Node qn = exo::Node::make_map({}, ""), qd = exo::Node::make_map({}, ""), com = exo::Node::make_sequence({}, "");
  for (int i = 0; i < kNumCoords; ++i) {
    qn.set(exo::sim::kCoordinateNames[i], number_node(o.observation[i]));
    qd.set(exo::sim::kCoordinateNames[i], number_node(o.observation[kNumCoords + i]));
  }
  for (double c : o.com_position) com.push_back(number_node(c));
  final_state.set("q", qn);
  final_state.set("qdot", qd);
  final_state.set("com", com);
  final_state.set("vertical_grf_bw", number_node((o.grf_r[1] + o.grf_l[1]) / model.body_weight()));
  out.set("final_state", final_state);
  if (!a.out.empty()) out.set("out", string_node(a.out));
  if (!a.sto.empty()) out.set("sto", string_node(a.sto));
  std::printf("%s\n", exo::io::to_json(out, 2).c_str());
  return st == exo::sim::SimStatus::kOk || fell ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Args a = parse_args(argc, argv);
    const exo::Node root = exo::io::load_yaml_file(a.model);
    exo::model::ModelSpec spec = exo::model::make_model_spec(root);
    if (!a.subject.empty()) {
      /* a subject file, or the name of a subject in the pipeline config (its `muscles` scalings) */
      exo::Node sub = exo::Node::make_null({}, "");
      if (is_subject_file(a.subject)) {
        sub = exo::io::load_yaml_file(a.subject);
      } else {
        const exo::Node cfg = exo::io::load_yaml_file(a.config);
        const exo::Node* s = cfg.find_path("subjects." + a.subject);
        if (s == nullptr) {
          throw InputError(a.config,
                           "--subject " + a.subject + ": no such subject under `subjects`");
        }
        sub = exo::Node::make_map(s->mark(), s->path());
        if (const exo::Node* m = s->find("muscles")) sub.set("muscles", *m);
      }
      spec = exo::model::apply_subject(spec, exo::model::make_subject_spec(sub));
    }
    Args args = a;
    if (!a.par.empty() && !a.initial_state_given && exo::io::file_exists(a.config)) {
      const exo::Node cfg = exo::io::load_yaml_file(a.config);
      if (const exo::Node* s = cfg.find_path("controller.initial_state"))
        args.initial_state = s->as_string();
    }
    if (a.muscles) return print_geometry(spec, a);
    if (!a.pose.empty()) throw InputError("--pose", "only used with --muscles");
    return simulate(spec, args, exo::io::sha256_file(a.model));
  } catch (const InputError& e) {
    std::fprintf(stderr, "exo-sim: %s\n%s", e.what(), kUsage);
    return 2;
  }
}
