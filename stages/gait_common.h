// Shared loading for the gait stage executables (exo-walk, exo-tune, exo-expert): the model of a
// named subject of pipeline.yaml, the GH2010 gains of a .par file (io::ParEntry →
// control::ParamValue), and back.
#pragma once

#include <string>
#include <vector>

#include "control/gh2010.h"
#include "core/error.h"
#include "core/node.h"
#include "gait/trajectory.h"
#include "io/hdf5.h"
#include "io/par.h"
#include "io/sto.h"
#include "io/trajectory.h"
#include "io/yaml.h"
#include "model/model_spec.h"
#include "sim/sim.h"

namespace exo::stages {

/// The model file of the config's `model` section with the named subject of `subjects` applied.
inline model::ModelSpec load_subject_model(const Node& root, const std::string& base_dir,
                                           const std::string& subject) {
  const Node& model = root.at("model");
  std::string file = model.at("file").as_string();
  if (!file.empty() && file[0] != '/') file = base_dir + "/" + file;
  model::ModelSpec spec = model::make_model_spec(io::load_yaml_file(file));
  const Node* subjects = root.find("subjects");
  const Node* s = subjects ? subjects->find(subject) : nullptr;
  if (!s) throw InputError("subjects." + subject, "no such subject in the config");
  /* the config's subject carries a `desc` the model's subject reader does not know: pass only the
   * scalings */
  Node scalings = Node::make_map(s->mark(), s->path());
  if (const Node* m = s->find("muscles")) scalings.set("muscles", *m);
  return model::apply_subject(spec, model::make_subject_spec(scalings));
}

/// Gains from a .par file's `best` column (must cover the layout exactly).
inline control::ReflexGains load_gains(const control::ParamLayout& layout,
                                       const std::string& path) {
  std::vector<control::ParamValue> values;
  for (const io::ParEntry& e : io::load_par_file(path)) values.push_back({e.name, e.best, e.mark});
  return control::make_gains(layout, values, path);
}

/// The initial state every gait episode starts from: the config's `controller.initial_state`, or
/// InitStateH0918Gait10ActA (the state the GH2010 initial guess was optimised with).
inline std::string controller_initial_state(const Node& root) {
  const Node* ctrl = root.find("controller");
  return ctrl ? ctrl->get_string("initial_state", "InitStateH0918Gait10ActA")
              : std::string("InitStateH0918Gait10ActA");
}

/// The simulation options of the config's `model.simulation` (absent: SimOptions defaults); throws
/// InputError naming the key.
inline sim::SimOptions load_sim_options(const Node& root) {
  const Node* model = root.find("model");
  const Node* sim = model ? model->find("simulation") : nullptr;
  return sim ? sim::make_sim_options(*sim) : sim::SimOptions{};
}

/// Writes gains as a .par (best = mean = the value; std given per parameter or 0).
inline void save_gains(const control::ParamLayout& layout, const control::ReflexGains& gains,
                       const std::string& path, const std::vector<double>& stds = {}) {
  std::vector<io::ParEntry> entries;
  const std::vector<control::ParamValue> named = control::named_values(layout, gains);
  for (std::size_t i = 0; i < named.size(); ++i)
    entries.push_back(
        {named[i].name, named[i].value, named[i].value, i < stds.size() ? stds[i] : 0.0, {}});
  io::save_par_file(path, entries);
}

/// Writes one episode in DESIGN.md's trajectory layout (io::write_trajectory of gait::to_episode):
/// a group with every series as a 2-D dataset (units, columns) and the attributes seed, fell,
/// duration.
inline void write_episode(io::H5Writer& w, const std::string& group, const gait::Trajectory& t,
                          std::uint64_t seed, bool fell, double duration) {
  io::write_trajectory(w, group, gait::to_episode(t, seed, fell, duration));
}

/// An OpenSim .sto table of one episode: every coordinate's value and speed (radians,
/// `/jointset/<joint>/<coord>/value|speed`) and every muscle's activation
/// (`/forceset/<muscle>/activation`), so it opens in OpenSim or SCONE Studio.
inline io::StoTable make_sto(const model::ModelSpec& spec, const gait::Trajectory& t,
                             const std::string& name) {
  io::StoTable s;
  s.name = name;
  auto joint_of = [&](const std::string& c) {
    for (const model::Coordinate& k : spec.coordinates)
      if (k.name == c) return k.joint;
    return std::string("unknown");
  };
  for (const char* c : sim::kCoordinateNames)
    s.columns.push_back("/jointset/" + joint_of(c) + "/" + c + "/value");
  for (const char* c : sim::kCoordinateNames)
    s.columns.push_back("/jointset/" + joint_of(c) + "/" + c + "/speed");
  for (const std::string& m : t.activation.columns)
    s.columns.push_back("/forceset/" + m + "/activation");
  s.time = t.time.column(0);
  for (std::size_t r = 0; r < t.rows(); ++r) {
    for (std::size_t c = 0; c < t.q.cols(); ++c) s.values.push_back(t.q.at(r, c));
    for (std::size_t c = 0; c < t.qdot.cols(); ++c) s.values.push_back(t.qdot.at(r, c));
    for (std::size_t c = 0; c < t.activation.cols(); ++c) s.values.push_back(t.activation.at(r, c));
  }
  return s;
}

/// Resolves a path written in the config relative to the config's folder.
inline std::string config_path(const std::string& base_dir, const std::string& written) {
  return !written.empty() && written[0] == '/' ? written : base_dir + "/" + written;
}

/// The initial state `name` of the spec (InputError naming `key` when missing).
inline const model::InitialState& find_init(const model::ModelSpec& spec, const std::string& name,
                                            const std::string& key) {
  const model::InitialState* s = model::find_initial_state(spec, name);
  if (!s) throw InputError(key, "no initial state \"" + name + "\" in the model");
  return *s;
}

}  // namespace exo::stages
