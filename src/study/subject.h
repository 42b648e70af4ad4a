// A subject of the study as the stages, tools and benchmarks load it: the model file of the config's `model`
// section with a named subject's scalings, the simulation options of `model.simulation`, the GH2010 controller
// and gains of a .par file, and the initial state every gait episode starts from. Also gains-file I/O
// (io::ParEntry ↔ control::ParamValue) and config paths. The study layer (src/study) may use every domain
// module, never pipeline: the stage mains read their context and call it.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "control/gh2010.h"
#include "core/node.h"
#include "model/model_spec.h"
#include "sim/sim.h"

namespace exo::study {

/// Resolves a path written in the config relative to the config's folder (absolute paths unchanged).
std::string config_path(const std::string& base_dir, const std::string& written);

/// The model file of the config's `model` section, no subject applied.
model::ModelSpec load_model(const Node& root, const std::string& base_dir);

/// The model file of the config's `model` section with the named subject of `subjects` applied; InputError
/// "subjects.<name>" when the config has no such subject.
model::ModelSpec load_subject_model(const Node& root, const std::string& base_dir, const std::string& subject);

/// `spec` with the named subject of the config's `subjects` applied (load_subject_model without reading the
/// model file again); InputError "subjects.<name>" when the config has no such subject.
model::ModelSpec apply_config_subject(const model::ModelSpec& spec, const Node& root, const std::string& subject);

/// The simulation options of the config's `model.simulation` (absent: SimOptions defaults); throws InputError
/// naming the key.
sim::SimOptions load_sim_options(const Node& root);

/// The initial state every gait episode starts from: the config's `controller.initial_state`, or
/// InitStateH0918Gait10ActA (the state the GH2010 initial guess was optimised with).
std::string controller_initial_state(const Node& root);
/// The config's `controller.variant` (v12 when absent); InputError at the key for an unknown one.
control::Gh2010Variant controller_variant(const Node& root);
/// The variant of the gains file `par_file` as a tool's `--variant` option says: the named one, or for "auto" the
/// one its parameter names match (control::variant_of_names). InputError naming --variant or the file.
control::Gh2010Variant gains_variant(const std::string& option, const std::string& par_file);

/// The initial state `name` of the spec (InputError naming `key` when missing).
const model::InitialState& find_init(const model::ModelSpec& spec, const std::string& name, const std::string& key);

/// Gains from a .par file's `best` column (must cover the layout exactly; errors name the file and line).
control::ReflexGains load_gains(const control::ParamLayout& layout, const std::string& path);

/// Writes gains as a .par (best = mean = the value; std given per parameter or 0).
void save_gains(const control::ParamLayout& layout, const control::ReflexGains& gains, const std::string& path,
                const std::vector<double>& stds = {});

/// A subject walking under its reflex controller: model, simulator, controller, gains and initial state. Not
/// movable: environments and walkers keep references into it.
struct Subject {
  std::string name;
  model::ModelSpec spec;
  std::unique_ptr<sim::Model> model;
  control::ControllerSpec controller;
  control::ReflexGains gains;  ///< empty when loaded without a gains file.
  model::InitialState init;

  Subject() = default;
  Subject(const Subject&) = delete;
  Subject& operator=(const Subject&) = delete;
};

/// The named subject of the config with the gains of `gains_file` (empty: no gains) and the controller's
/// initial state, simulated with the config's `model.simulation` options.
std::unique_ptr<Subject> load_subject(const Node& root, const std::string& base_dir, const std::string& subject,
                                      const std::string& gains_file);
/// As above with the given simulation options instead of the config's.
std::unique_ptr<Subject> load_subject(const Node& root, const std::string& base_dir, const std::string& subject,
                                      const std::string& gains_file, const sim::SimOptions& sim_options);

}  // namespace exo::study
