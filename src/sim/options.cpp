// The option side of src/sim: IntegratorKind and SimStatus names, SimOptions::validate and
// make_sim_options (SimOptions from a config section).
#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"
#include "sim/sim.h"

namespace exo::sim {

const char* to_string(IntegratorKind k) {
  switch (k) {
    case IntegratorKind::kSemiExplicitEuler2:
      return "semi_explicit_euler2";
    case IntegratorKind::kSemiExplicitEuler:
      return "semi_explicit_euler";
    case IntegratorKind::kRungeKuttaMerson:
      return "runge_kutta_merson";
    case IntegratorKind::kRungeKutta3:
      return "runge_kutta3";
    case IntegratorKind::kSymplecticEuler:
      return "symplectic_euler";
    case IntegratorKind::kSemiImplicitEuler:
      return "semi_implicit_euler";
  }
  return "?";
}

namespace {
constexpr IntegratorKind kAllIntegratorKinds[] = {
    IntegratorKind::kSemiExplicitEuler2, IntegratorKind::kSemiExplicitEuler,
    IntegratorKind::kRungeKuttaMerson,   IntegratorKind::kRungeKutta3,
    IntegratorKind::kSymplecticEuler,    IntegratorKind::kSemiImplicitEuler};
}  // namespace

std::optional<IntegratorKind> find_integrator_kind(const std::string& name) {
  for (IntegratorKind k : kAllIntegratorKinds)
    if (name == to_string(k)) return k;
  return std::nullopt;
}

std::string integrator_kind_names() {
  std::string out;
  const std::size_t n = std::size(kAllIntegratorKinds);
  for (std::size_t i = 0; i < n; ++i)
    out += (i == 0       ? ""
            : i + 1 == n ? " or "
                         : ", ") +
           std::string(to_string(kAllIntegratorKinds[i]));
  return out;
}

const char* to_string(SimStatus s) {
  switch (s) {
    case SimStatus::kOk:
      return "ok";
    case SimStatus::kFell:
      return "fell";
    case SimStatus::kNumericalFailure:
      return "numerical_failure";
    case SimStatus::kIntegratorFailure:
      return "integrator_failure";
  }
  return "?";
}

std::optional<std::string> SimOptions::validate() const {
  auto bad = [](const char* key, const char* what, double v) {
    return std::string(key) + ": expected " + what + ", got " + std::to_string(v);
  };
  if (!(control_step > 0 && control_step <= 1))
    return bad("control_step", "a step in (0, 1] s", control_step);
  if (!(accuracy > 0 && accuracy < 1)) return bad("accuracy", "a value in (0, 1)", accuracy);
  if (!(max_step > 0)) return bad("max_step", "> 0 s", max_step);
  if (!(fixed_step > 0 && fixed_step <= control_step))
    return bad("fixed_step", "a step in (0, control_step]", fixed_step);
  if ((integrator == IntegratorKind::kSemiExplicitEuler ||
       integrator == IntegratorKind::kSymplecticEuler ||
       integrator == IntegratorKind::kSemiImplicitEuler) &&
      std::abs(control_step / fixed_step - std::round(control_step / fixed_step)) > 1e-9)
    return bad("fixed_step", "a whole fraction of control_step", fixed_step);
  if (!(exo_torque_limit >= 0)) return bad("exo_torque_limit", ">= 0 N·m", exo_torque_limit);
  if (!(fall_com_fraction >= 0 && fall_com_fraction < 1))
    return bad("fall_com_fraction", "a fraction in [0, 1)", fall_com_fraction);
  if (!(max_speed > 0)) return bad("max_speed", "> 0", max_speed);
  if (!std::isfinite(gravity_scale)) return bad("gravity_scale", "a finite number", gravity_scale);
  return std::nullopt;
}

namespace {

/* One key of a sim options section: its name (the SimOptions field's) and how its value is read. */
struct OptionKey {
  const char* name;
  void (*read)(const Node& v, SimOptions& o);
};

/* Every SimOptions field a config may set (all but gravity_scale, a test knob), in field order. */
constexpr OptionKey kOptionKeys[] = {
    {"integrator",
     [](const Node& v, SimOptions& o) {
       const auto kind = find_integrator_kind(v.as_string());
       if (!kind) v.fail("expected " + integrator_kind_names() + ", got " + v.describe());
       o.integrator = *kind;
     }},
    {"accuracy", [](const Node& v, SimOptions& o) { o.accuracy = v.as_double(); }},
    {"max_step", [](const Node& v, SimOptions& o) { o.max_step = v.as_double(); }},
    {"fixed_step", [](const Node& v, SimOptions& o) { o.fixed_step = v.as_double(); }},
    {"control_step", [](const Node& v, SimOptions& o) { o.control_step = v.as_double(); }},
    {"muscles", [](const Node& v, SimOptions& o) { o.muscles = v.as_bool(); }},
    {"contact", [](const Node& v, SimOptions& o) { o.contact = v.as_bool(); }},
    {"knee_limits", [](const Node& v, SimOptions& o) { o.knee_limits = v.as_bool(); }},
    {"hip_ankle_limits", [](const Node& v, SimOptions& o) { o.hip_ankle_limits = v.as_bool(); }},
    {"exo_torque_limit", [](const Node& v, SimOptions& o) { o.exo_torque_limit = v.as_double(); }},
    {"fall_com_fraction",
     [](const Node& v, SimOptions& o) { o.fall_com_fraction = v.as_double(); }},
    {"max_speed", [](const Node& v, SimOptions& o) { o.max_speed = v.as_double(); }},
    {"metabolic_model",
     [](const Node& v, SimOptions& o) {
       const std::string& m = v.as_string();
       if (m == "wang2012")
         o.metabolic_model = MetabolicModel::kWang2012;
       else if (m == "uchida2016")
         o.metabolic_model = MetabolicModel::kUchida2016;
       else
         v.fail("expected wang2012 or uchida2016, got " + v.describe());
     }},
};

}  // namespace

std::vector<std::string> sim_option_keys() {
  std::vector<std::string> keys;
  for (const OptionKey& k : kOptionKeys) keys.emplace_back(k.name);
  return keys;
}

SimOptions make_sim_options(const Node& node) {
  SimOptions o;
  if (node.is_null()) return o;
  if (!node.is_map()) node.fail("expected a map of sim options, got " + node.describe());
  for (const Node::Entry& e : node.entries()) {
    const OptionKey* key = nullptr;
    for (const OptionKey& k : kOptionKeys)
      if (e.key == k.name) key = &k;
    if (!key) {
      std::string list;
      for (const OptionKey& k : kOptionKeys)
        list += (list.empty() ? "" : ", ") + std::string(k.name);
      throw InputError(e.key_mark, e.value.path(), "unknown key (expected one of: " + list + ")");
    }
    key->read(e.value, o);
  }
  if (auto err = o.validate()) {
    /* validate() says "<key>: expected ..., got ...": the error is at that key where the section sets it */
    const std::size_t colon = err->find(": ");
    const Node* at = colon == std::string::npos ? nullptr : node.find(err->substr(0, colon));
    if (at != nullptr) at->fail(err->substr(colon + 2));
    node.fail(*err);
  }
  return o;
}

}  // namespace exo::sim
