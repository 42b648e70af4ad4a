#include "study/subject.h"

#include "core/error.h"
#include "gait/closed_loop.h"
#include "io/par.h"
#include "io/yaml.h"

namespace exo::study {

std::string config_path(const std::string& base_dir, const std::string& written) {
  return !written.empty() && written[0] == '/' ? written : base_dir + "/" + written;
}

model::ModelSpec load_model(const Node& root, const std::string& base_dir) {
  return model::make_model_spec(io::load_yaml_file(config_path(base_dir, root.at("model").at("file").as_string())));
}

model::ModelSpec load_subject_model(const Node& root, const std::string& base_dir, const std::string& subject) {
  return apply_config_subject(load_model(root, base_dir), root, subject);
}

model::ModelSpec apply_config_subject(const model::ModelSpec& spec, const Node& root, const std::string& subject) {
  const Node* subjects = root.find("subjects");
  const Node* s = subjects ? subjects->find(subject) : nullptr;
  if (!s) throw InputError("subjects." + subject, "no such subject in the config");
  /* the config's subject carries a `desc` the model's subject reader does not know: pass only the scalings */
  Node scalings = Node::make_map(s->mark(), s->path());
  if (const Node* m = s->find("muscles")) scalings.set("muscles", *m);
  return model::apply_subject(spec, model::make_subject_spec(scalings));
}

sim::SimOptions load_sim_options(const Node& root) {
  const Node* model = root.find("model");
  const Node* sim = model ? model->find("simulation") : nullptr;
  return sim ? sim::make_sim_options(*sim) : sim::SimOptions{};
}

std::string controller_initial_state(const Node& root) {
  const Node* ctrl = root.find("controller");
  return ctrl ? ctrl->get_string("initial_state", "InitStateH0918Gait10ActA")
              : std::string("InitStateH0918Gait10ActA");
}

control::Gh2010Variant controller_variant(const Node& root) {
  const Node* v = root.find_path("controller.variant");
  if (v == nullptr) return control::Gh2010Variant::kV12;
  for (control::Gh2010Variant k : control::kAllGh2010Variants)
    if (v->as_string() == control::to_string(k)) return k;
  v->fail("unknown ControllerGH2010 variant " + v->describe() + " (known: " + control::gh2010_variant_names() + ")");
}

control::Gh2010Variant gains_variant(const std::string& option, const std::string& par_file) {
  if (option != "auto") return control::parse_gh2010_variant(option, "--variant");
  std::vector<std::string> names;
  for (const io::ParEntry& e : io::load_par_file(par_file)) names.push_back(e.name);
  return control::variant_of_names(names, par_file);
}

const model::InitialState& find_init(const model::ModelSpec& spec, const std::string& name, const std::string& key) {
  const model::InitialState* s = model::find_initial_state(spec, name);
  if (!s) throw InputError(key, "no initial state \"" + name + "\" in the model");
  return *s;
}

control::ReflexGains load_gains(const control::ParamLayout& layout, const std::string& path) {
  std::vector<control::ParamValue> values;
  for (const io::ParEntry& e : io::load_par_file(path)) values.push_back({e.name, e.best, e.mark});
  return control::make_gains(layout, values, path);
}

void save_gains(const control::ParamLayout& layout, const control::ReflexGains& gains, const std::string& path,
                const std::vector<double>& stds) {
  std::vector<io::ParEntry> entries;
  const std::vector<control::ParamValue> named = control::named_values(layout, gains);
  for (std::size_t i = 0; i < named.size(); ++i)
    entries.push_back({named[i].name, named[i].value, named[i].value, i < stds.size() ? stds[i] : 0.0, {}});
  io::save_par_file(path, entries);
}

std::unique_ptr<Subject> load_subject(const Node& root, const std::string& base_dir, const std::string& subject,
                                      const std::string& gains_file) {
  return load_subject(root, base_dir, subject, gains_file, load_sim_options(root));
}

std::unique_ptr<Subject> load_subject(const Node& root, const std::string& base_dir, const std::string& subject,
                                      const std::string& gains_file, const sim::SimOptions& sim_options) {
  auto s = std::make_unique<Subject>();
  s->name = subject;
  s->spec = load_subject_model(root, base_dir, subject);
  s->model = std::make_unique<sim::Model>(s->spec, sim_options);
  s->controller = gait::make_controller(*s->model, controller_variant(root));
  if (!gains_file.empty()) s->gains = load_gains(s->controller.layout, gains_file);
  s->init = find_init(s->spec, controller_initial_state(root), "controller.initial_state");
  return s;
}

}  // namespace exo::study
