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

#include "cli.h"
#include "control/gh2010.h"
#include "control/parameters.h"
#include "core/error.h"
#include "core/node.h"
#include "gait/closed_loop.h"
#include "gait/walker.h"
#include "io/atomic_file.h"
#include "io/hash.h"
#include "io/hdf5.h"
#include "io/par.h"
#include "io/provenance.h"
#include "io/sto.h"
#include "io/trajectory.h"
#include "io/yaml.h"
#include "model/model_spec.h"
#include "sim/sim.h"

namespace {

using exo::InputError;
using exo::sim::kNumCoords;
using exo::sim::kNumExo;

constexpr const char* kUsage =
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
    "               [--par|--params GAINS.par (GH2010v12 reflex controller instead of constant "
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

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

struct Args {
  std::string model = "data/models/h0914v3.yaml";
  double seconds = 1;
  std::string excitation = "0.05";
  std::string exo;
  std::string initial_state = "InitStateGait10";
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
  std::string s = "{\"pose\": {";
  for (int i = 0; i < kNumCoords; ++i)
    s += std::string(i ? ", " : "") + exo::json_quote(exo::sim::kCoordinateNames[i]) + ": " +
         json_number(q[i]);
  s += "},\n \"units\": {\"mtu_length\": \"m\", \"moment_arms\": \"m (r = -dL/dq)\"},\n "
       "\"muscles\": [";
  for (std::size_t m = 0; m < g.muscles.size(); ++m) {
    const auto& e = g.muscles[m];
    s += std::string(m ? ",\n  " : "\n  ") + "{\"name\": " + exo::json_quote(e.muscle) +
         ", \"mtu_length\": " + json_number(e.mtu_length) + ", \"moment_arms\": {";
    for (std::size_t k = 0; k < e.coordinates.size(); ++k)
      s += std::string(k ? ", " : "") + exo::json_quote(e.coordinates[k]) + ": " +
           json_number(e.moment_arms[k]);
    s += "}}";
  }
  s += "]}\n";
  std::fputs(s.c_str(), stdout);
  return 0;
}

/* Per-step rows of the trajectory (row-major). */
struct Trajectory {
  std::vector<double> time, q, qdot, grf_r, grf_l, cop_r, cop_l, trunk, com, metab, exc, act, fib,
      force, exo, lim;
  void add(const exo::sim::StepOutputs& o) {
    time.push_back(o.time);
    q.insert(q.end(), o.observation.begin(), o.observation.begin() + kNumCoords);
    qdot.insert(qdot.end(), o.observation.begin() + kNumCoords, o.observation.end());
    grf_r.insert(grf_r.end(), o.grf_r.begin(), o.grf_r.end());
    grf_l.insert(grf_l.end(), o.grf_l.begin(), o.grf_l.end());
    cop_r.insert(cop_r.end(), o.cop_r.begin(), o.cop_r.end());
    cop_l.insert(cop_l.end(), o.cop_l.begin(), o.cop_l.end());
    trunk.insert(trunk.end(), o.trunk_velocity.begin(), o.trunk_velocity.end());
    com.insert(com.end(), o.com_position.begin(), o.com_position.end());
    metab.insert(metab.end(), o.metabolic_power.begin(), o.metabolic_power.end());
    metab.push_back(o.metabolic_total);
    exc.insert(exc.end(), o.excitation.begin(), o.excitation.end());
    act.insert(act.end(), o.activation.begin(), o.activation.end());
    fib.insert(fib.end(), o.fiber_length.begin(), o.fiber_length.end());
    force.insert(force.end(), o.force.begin(), o.force.end());
    exo.insert(exo.end(), o.exo_torque.begin(), o.exo_torque.end());
    lim.insert(lim.end(), o.limit_torque.begin(), o.limit_torque.end());
  }
};

/* --subject names a YAML file (else: a subject of the pipeline config's `subjects`). */
bool is_subject_file(const std::string& subject) {
  return subject.find(".yaml") != std::string::npos || subject.find(".yml") != std::string::npos;
}

std::string joint_of(const exo::model::ModelSpec& spec, const std::string& coord) {
  for (const auto& c : spec.coordinates)
    if (c.name == coord) return c.joint;
  return "unknown";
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
      throw InputError("--excitation " + name, "expected a value in [0, 1], got " + json_number(v));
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
  /* Optional reflex controller. */
  std::optional<exo::control::ControllerSpec> cspec;
  exo::control::ReflexGains gains;
  exo::sim::ResetOptions ro;
  ro.initial_load = a.initial_load;
  ro.equilibration_activation = a.activation;
  if (!a.par.empty()) {
    std::vector<std::string> names;
    for (const auto& m : spec.muscles) names.push_back(m.name);
    cspec = exo::control::make_gh2010v12_spec(names);
    cspec->control_step = a.sim.control_step;
    std::vector<exo::control::ParamValue> values;
    for (const auto& e : exo::io::load_par_file(a.par)) values.push_back({e.name, e.best, e.mark});
    gains = exo::control::make_gains(cspec->layout, values, a.par);
  }
  const auto start_time = exo::io::utc_now_iso8601();
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  exo::sim::Model model(spec, a.sim);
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
  Trajectory tr;
  tr.add(data.outputs());
  const long n_steps = std::lround(a.seconds / a.sim.control_step);
  for (long k = 0; k < n_steps && st == exo::sim::SimStatus::kOk; ++k) {
    st = walker ? walker->step(cmd) : exo::sim::step(*plain, u, cmd);
    if (st == exo::sim::SimStatus::kOk || st == exo::sim::SimStatus::kFell) tr.add(data.outputs());
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  const double sim_time = data.time();
  const bool fell = st == exo::sim::SimStatus::kFell;
  const std::size_t rows = tr.time.size();

  std::vector<std::string> coords(exo::sim::kCoordinateNames.begin(),
                                  exo::sim::kCoordinateNames.end());
  std::vector<std::string> muscles;
  for (const auto& m : spec.muscles) muscles.push_back(m.name);
  std::string config =
      "{\"model\": " + exo::json_quote(a.model) + ", \"seconds\": " + json_number(a.seconds) +
      ", \"excitation\": " + exo::json_quote(a.excitation) +
      ", \"exo\": " + exo::json_quote(a.exo) +
      ", \"initial_state\": " + exo::json_quote(a.initial_state) +
      ", \"initial_load\": " + json_number(a.initial_load) +
      ", \"activation\": " + json_number(a.activation) +
      ", \"subject\": " + exo::json_quote(a.subject) + ", \"par\": " + exo::json_quote(a.par) +
      ", \"integrator\": " + exo::json_quote(exo::sim::to_string(a.sim.integrator)) +
      ", \"accuracy\": " + json_number(a.sim.accuracy) +
      ", \"fixed_step\": " + json_number(a.sim.fixed_step) +
      ", \"control_step\": " + json_number(a.sim.control_step) + "}";
  if (!a.out.empty()) {
    exo::io::H5Writer w(a.out);
    exo::io::Provenance p;
    p.stage = "exo-sim";
    p.config_hash = exo::io::sha256_hex(config);
    p.input_hashes.emplace_back(a.model, model_text_hash);
    if (!a.subject.empty()) {
      /* a subject file is an input; a subject named from the pipeline config makes the config one
       */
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
    p.config_yaml = config + "\n";  // JSON is valid YAML
    w.set_provenance(p);
    /* One episode in DESIGN.md's layout through the project's one episode writer
       (io::write_trajectory); cop_*, com_position, fiber_length and muscle_force ride along as
       extra blocks. */
    auto block = [&](const std::vector<double>& v, const char* units,
                     std::vector<std::string> cols) {
      exo::Block b;
      b.units = units;
      b.values = Eigen::Map<const exo::RowMatrix>(v.data(), static_cast<Eigen::Index>(rows),
                                                  static_cast<Eigen::Index>(cols.size()));
      b.columns = std::move(cols);
      return b;
    };
    const std::vector<std::string> xyz = {"x", "y", "z"};
    std::vector<std::string> mcols = muscles;
    mcols.push_back("total");
    exo::Trajectory e;
    e.time = Eigen::Map<const Eigen::VectorXd>(tr.time.data(), static_cast<Eigen::Index>(rows));
    e.q = block(tr.q, "rad|m", coords);
    e.qdot = block(tr.qdot, "rad/s|m/s", coords);
    e.grf_r = block(tr.grf_r, "N", xyz);
    e.grf_l = block(tr.grf_l, "N", xyz);
    e.trunk_velocity = block(tr.trunk, "m/s", xyz);
    e.metabolic_power = block(tr.metab, "W", mcols);
    e.excitation = block(tr.exc, "1", muscles);
    e.activation = block(tr.act, "1", muscles);
    e.exo_torque =
        block(tr.exo, "N*m",
              {exo::sim::kExoCoordinateNames.begin(), exo::sim::kExoCoordinateNames.end()});
    e.limit_torque =
        block(tr.lim, "N*m",
              {exo::sim::kLimitCoordinateNames.begin(), exo::sim::kLimitCoordinateNames.end()});
    e.extra.emplace_back("cop_r", block(tr.cop_r, "m", xyz));
    e.extra.emplace_back("cop_l", block(tr.cop_l, "m", xyz));
    e.extra.emplace_back("com_position", block(tr.com, "m", xyz));
    e.extra.emplace_back("fiber_length", block(tr.fib, "m", muscles));
    e.extra.emplace_back("muscle_force", block(tr.force, "1", muscles));
    e.seed = 0;
    e.fell = fell;
    e.duration = sim_time;
    exo::io::write_trajectory(w, "/episode_000", e);
    w.set_attribute("/episode_000", "status", exo::sim::to_string(st));
    w.commit();
  }
  if (!a.sto.empty()) {
    exo::io::StoTable t;
    t.name = "exo-sim";
    for (const auto& c : coords)
      t.columns.push_back("/jointset/" + joint_of(spec, c) + "/" + c + "/value");
    for (const auto& c : coords)
      t.columns.push_back("/jointset/" + joint_of(spec, c) + "/" + c + "/speed");
    t.time = tr.time;
    for (std::size_t r = 0; r < rows; ++r) {
      t.values.insert(t.values.end(), tr.q.begin() + r * kNumCoords,
                      tr.q.begin() + (r + 1) * kNumCoords);
      t.values.insert(t.values.end(), tr.qdot.begin() + r * kNumCoords,
                      tr.qdot.begin() + (r + 1) * kNumCoords);
    }
    exo::io::save_sto(a.sto, t);
  }
  const auto& o = data.outputs();
  std::string s =
      "{\"simulated_time\": " + json_number(sim_time) + ", \"wall_time\": " + json_number(wall) +
      ", \"real_time_factor\": " + json_number(sim_time / wall) +
      ", \"cpu_time\": " + json_number(cpu) +
      ", \"cpu_real_time_factor\": " + json_number(sim_time / cpu) + ", \"average_speed\": " +
      json_number(rows > 1 && sim_time > 0 ? (tr.com[3 * (rows - 1)] - tr.com[0]) / sim_time
                                           : 0.0) +
      ", \"fell\": " + (fell ? "true" : "false") +
      ", \"status\": " + exo::json_quote(exo::sim::to_string(st)) +
      ", \"integrator\": " + exo::json_quote(exo::sim::to_string(a.sim.integrator)) +
      ", \"integrator_steps\": " + std::to_string(data.num_steps()) +
      ", \"evaluations\": " + std::to_string(data.num_evaluations()) +
      ",\n \"final_state\": {\"q\": {";
  for (int i = 0; i < kNumCoords; ++i)
    s += std::string(i ? ", " : "") + exo::json_quote(coords[i]) + ": " +
         json_number(o.observation[i]);
  s += "}, \"qdot\": {";
  for (int i = 0; i < kNumCoords; ++i)
    s += std::string(i ? ", " : "") + exo::json_quote(coords[i]) + ": " +
         json_number(o.observation[kNumCoords + i]);
  s += "}, \"com\": [" + json_number(o.com_position[0]) + ", " + json_number(o.com_position[1]) +
       ", " + json_number(o.com_position[2]) +
       "], \"vertical_grf_bw\": " + json_number((o.grf_r[1] + o.grf_l[1]) / model.body_weight()) +
       "}";
  if (!a.out.empty()) s += ", \"out\": " + exo::json_quote(a.out);
  if (!a.sto.empty()) s += ", \"sto\": " + exo::json_quote(a.sto);
  s += "}\n";
  std::fputs(s.c_str(), stdout);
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
