// The model as data: reading a ModelSpec from a config tree (every key checked, SI units) and the look-ups by
// name. Writing it back as a tree (to_node) is in spec_writer.cpp, validation in validate.cpp, subjects in
// subject.cpp.
#include "model/model_spec.h"

#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <numbers>
#include <set>
#include <sstream>

namespace exo::model {
namespace {

/* Rejects keys not in `allowed` so that a typo in a model file is an error, not a silent default.
 */
void check_keys(const Node& map, std::initializer_list<std::string_view> allowed) {
  if (!map.is_map()) map.fail("expected a map, got " + map.describe());
  exo::check_keys(map, std::vector<std::string>(allowed.begin(), allowed.end()));
}

const Node& require_map(const Node& n) {
  if (!n.is_map()) n.fail("expected a map, got " + n.describe());
  return n;
}

const Node& require_sequence(const Node& n) {
  if (!n.is_sequence()) n.fail("expected a sequence, got " + n.describe());
  return n;
}

Vec3 read_vec3(const Node& n) {
  if (!n.is_sequence() || n.size() != 3)
    n.fail("expected a sequence of 3 numbers, got " + n.describe());
  std::vector<double> v = n.as_double_vector();
  for (double x : v) {
    if (!std::isfinite(x)) n.fail("expected finite numbers");
  }
  return {v[0], v[1], v[2]};
}

double read_finite(const Node& n) {
  double v = n.as_double();
  if (!std::isfinite(v)) n.fail("expected a finite number, got " + n.describe());
  return v;
}

double read_positive(const Node& n) {
  double v = n.as_double();
  if (!(v > 0) || !std::isfinite(v)) n.fail("expected a positive number, got " + n.describe());
  return v;
}

double read_nonnegative(const Node& n) {
  double v = n.as_double();
  if (!(v >= 0) || !std::isfinite(v)) n.fail("expected a number ≥ 0, got " + n.describe());
  return v;
}

std::string read_name(const Node& n) {
  if (!n.is_scalar()) n.fail("expected a name, got " + n.describe());
  const std::string& s = n.as_string();
  if (s.empty()) n.fail("expected a non-empty name");
  return s;
}

Side side_of(std::string_view name) {
  if (name.size() > 2 && name.substr(name.size() - 2) == "_r") return Side::kRight;
  if (name.size() > 2 && name.substr(name.size() - 2) == "_l") return Side::kLeft;
  return Side::kNone;
}

std::vector<NamedValue> read_named_values(const Node& n) {
  require_map(n);
  std::vector<NamedValue> out;
  for (const Node::Entry& e : n.entries()) out.push_back({e.key, read_finite(e.value)});
  return out;
}

Body read_body(const Node& n) {
  check_keys(n, {"name", "mass", "com", "inertia"});
  Body b;
  b.name = read_name(n.at("name"));
  b.mass = read_positive(n.at("mass"));
  b.com = read_vec3(n.at("com"));
  b.inertia = read_vec3(n.at("inertia"));
  for (double i : b.inertia) {
    if (!(i > 0)) n.at("inertia").fail("expected positive principal moments");
  }
  return b;
}

Joint read_joint(const Node& n) {
  check_keys(n, {"name", "type", "parent", "child", "location_in_parent", "location_in_child",
                 "coordinates"});
  Joint j;
  j.name = read_name(n.at("name"));
  const Node& type = n.at("type");
  const std::string& t = type.as_string();
  if (t == "planar") {
    j.type = JointType::kPlanar;
  } else if (t == "pin") {
    j.type = JointType::kPin;
  } else if (t == "weld") {
    j.type = JointType::kWeld;
  } else {
    type.fail("expected planar, pin or weld, got " + type.describe());
  }
  j.parent = read_name(n.at("parent"));
  j.child = read_name(n.at("child"));
  j.location_in_parent = read_vec3(n.at("location_in_parent"));
  j.location_in_child = read_vec3(n.at("location_in_child"));
  const Node& coords = require_sequence(n.at("coordinates"));
  j.coordinates = coords.as_string_vector();
  std::size_t expected = j.type == JointType::kPlanar ? 3 : j.type == JointType::kPin ? 1 : 0;
  if (j.coordinates.size() != expected) {
    coords.fail("expected " + std::to_string(expected) + " coordinate(s) for a " + t +
                " joint, got " + std::to_string(j.coordinates.size()));
  }
  return j;
}

Coordinate read_coordinate(const Node& n) {
  check_keys(n, {"name", "joint", "kind", "default", "range"});
  Coordinate c;
  c.name = read_name(n.at("name"));
  c.joint = read_name(n.at("joint"));
  const Node& kind = n.at("kind");
  if (kind.as_string() == "rotational") {
    c.kind = CoordinateKind::kRotational;
  } else if (kind.as_string() == "translational") {
    c.kind = CoordinateKind::kTranslational;
  } else {
    kind.fail("expected rotational or translational, got " + kind.describe());
  }
  c.default_value = read_finite(n.at("default"));
  const Node& range = n.at("range");
  std::vector<double> r = range.as_double_vector();
  if (r.size() != 2 || !(r[0] < r[1]))
    range.fail("expected [min, max] with min < max, got " + range.describe());
  c.range_min = r[0];
  c.range_max = r[1];
  return c;
}

CoordinateLimit read_limit(const Node& n) {
  check_keys(n, {"name", "coordinate", "model", "lower", "upper", "lower_stiffness",
                 "upper_stiffness", "damping", "transition", "enabled"});
  CoordinateLimit l;
  l.name = read_name(n.at("name"));
  l.coordinate = read_name(n.at("coordinate"));
  const Node& model = n.at("model");
  if (model.as_string() == "opensim") {
    l.model = LimitModel::kOpenSimCoordinateLimit;
  } else if (model.as_string() == "hyfydy") {
    l.model = LimitModel::kHyfydy;
  } else {
    model.fail("expected opensim or hyfydy, got " + model.describe());
  }
  l.lower = read_finite(n.at("lower"));
  l.upper = read_finite(n.at("upper"));
  if (!(l.lower < l.upper)) n.at("upper").fail("expected upper > lower");
  l.lower_stiffness = read_nonnegative(n.at("lower_stiffness"));
  l.upper_stiffness = read_nonnegative(n.at("upper_stiffness"));
  l.damping = read_nonnegative(n.at("damping"));
  if (l.model == LimitModel::kOpenSimCoordinateLimit) {
    l.transition = read_positive(n.at("transition"));
  } else if (const Node* t = n.find("transition")) {
    l.transition = read_nonnegative(*t);
  }
  if (const Node* e = n.find("enabled")) l.enabled_by_default = e->as_bool();
  return l;
}

const std::initializer_list<std::string_view> kMuscleDefaultKeys = {
    "max_contraction_velocity", "activation_time_constant", "deactivation_time_constant",
    "minimum_activation", "fiber_damping"};

void apply_muscle_defaults(const Node& n, Muscle* m) {
  if (const Node* v = n.find("max_contraction_velocity"))
    m->max_contraction_velocity = read_positive(*v);
  if (const Node* v = n.find("activation_time_constant"))
    m->activation_time_constant = read_positive(*v);
  if (const Node* v = n.find("deactivation_time_constant"))
    m->deactivation_time_constant = read_positive(*v);
  if (const Node* v = n.find("minimum_activation")) m->minimum_activation = read_nonnegative(*v);
  if (const Node* v = n.find("fiber_damping")) m->fiber_damping = read_positive(*v);
}

Muscle read_muscle(const Node& n, const Node* defaults) {
  check_keys(n, {"name", "max_isometric_force", "optimal_fiber_length", "tendon_slack_length",
                 "pennation_angle", "path", "max_contraction_velocity", "activation_time_constant",
                 "deactivation_time_constant", "minimum_activation", "fiber_damping"});
  Muscle m;
  m.name = read_name(n.at("name"));
  m.side = side_of(m.name);
  m.max_isometric_force = read_positive(n.at("max_isometric_force"));
  m.optimal_fiber_length = read_positive(n.at("optimal_fiber_length"));
  m.tendon_slack_length = read_positive(n.at("tendon_slack_length"));
  m.pennation_angle = read_nonnegative(n.at("pennation_angle"));
  if (m.pennation_angle >= std::numbers::pi / 2)
    n.at("pennation_angle").fail("expected an angle below π/2 rad");
  if (defaults != nullptr) apply_muscle_defaults(*defaults, &m);
  apply_muscle_defaults(n, &m);
  const Node& path = require_sequence(n.at("path"));
  if (path.size() < 2)
    path.fail("expected at least 2 path points, got " + std::to_string(path.size()));
  for (const Node& p : path.items()) {
    check_keys(p, {"body", "location"});
    m.path.push_back({read_name(p.at("body")), read_vec3(p.at("location"))});
  }
  return m;
}

ContactSpec read_contact(const Node& n) {
  check_keys(n, {"spheres", "material"});
  ContactSpec c;
  for (const Node& s : require_sequence(n.at("spheres")).items()) {
    check_keys(s, {"name", "body", "location", "radius"});
    ContactSphere sp;
    sp.name = read_name(s.at("name"));
    sp.body = read_name(s.at("body"));
    sp.side = side_of(sp.body);
    sp.location = read_vec3(s.at("location"));
    sp.radius = read_positive(s.at("radius"));
    c.spheres.push_back(sp);
  }
  const Node& m = n.at("material");
  check_keys(m, {"stiffness", "dissipation", "static_friction", "dynamic_friction",
                 "viscous_friction", "transition_velocity"});
  c.material.stiffness = read_positive(m.at("stiffness"));
  c.material.dissipation = read_nonnegative(m.at("dissipation"));
  c.material.static_friction = read_nonnegative(m.at("static_friction"));
  c.material.dynamic_friction = read_nonnegative(m.at("dynamic_friction"));
  c.material.viscous_friction = read_nonnegative(m.at("viscous_friction"));
  c.material.transition_velocity = read_positive(m.at("transition_velocity"));
  return c;
}

InitialState read_initial_state(const Node& n) {
  check_keys(n, {"name", "source", "values", "velocities", "activations"});
  InitialState s;
  s.name = read_name(n.at("name"));
  s.source = n.get_string("source", "");
  s.values = read_named_values(n.at("values"));
  s.velocities = read_named_values(n.at("velocities"));
  if (const Node* a = n.find("activations")) s.activations = read_named_values(*a);
  return s;
}

}  // namespace

ModelSpec make_model_spec(const Node& root) {
  check_keys(root, {"name", "sources", "gravity", "bodies", "joints", "coordinates", "limits",
                    "muscle_defaults", "muscles", "contact", "initial_states"});
  ModelSpec spec;
  spec.name = read_name(root.at("name"));
  if (const Node* s = root.find("sources")) spec.sources = require_sequence(*s).as_string_vector();
  spec.gravity = read_vec3(root.at("gravity"));
  for (const Node& b : require_sequence(root.at("bodies")).items())
    spec.bodies.push_back(read_body(b));
  for (const Node& j : require_sequence(root.at("joints")).items())
    spec.joints.push_back(read_joint(j));
  for (const Node& c : require_sequence(root.at("coordinates")).items()) {
    spec.coordinates.push_back(read_coordinate(c));
  }
  if (const Node* l = root.find("limits")) {
    for (const Node& x : require_sequence(*l).items()) spec.limits.push_back(read_limit(x));
  }
  const Node* defaults = root.find("muscle_defaults");
  if (defaults != nullptr) check_keys(*defaults, kMuscleDefaultKeys);
  for (const Node& m : require_sequence(root.at("muscles")).items()) {
    spec.muscles.push_back(read_muscle(m, defaults));
  }
  spec.contact = read_contact(root.at("contact"));
  if (const Node* s = root.find("initial_states")) {
    for (const Node& x : require_sequence(*s).items())
      spec.initial_states.push_back(read_initial_state(x));
  }
  if (std::optional<std::string> problem = validate(spec)) root.fail("invalid model: " + *problem);
  return spec;
}

const Body* find_body(const ModelSpec& spec, std::string_view name) {
  for (const Body& b : spec.bodies) {
    if (b.name == name) return &b;
  }
  return nullptr;
}

const Joint* find_joint_of_child(const ModelSpec& spec, std::string_view child) {
  for (const Joint& j : spec.joints) {
    if (j.child == child) return &j;
  }
  return nullptr;
}

const Muscle* find_muscle(const ModelSpec& spec, std::string_view name) {
  for (const Muscle& m : spec.muscles) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

int find_coordinate_index(const ModelSpec& spec, std::string_view name) {
  for (std::size_t i = 0; i < spec.coordinates.size(); ++i) {
    if (spec.coordinates[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

const InitialState* find_initial_state(const ModelSpec& spec, std::string_view name) {
  for (const InitialState& s : spec.initial_states) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

std::vector<std::string> muscle_names(const ModelSpec& spec) {
  std::vector<std::string> n;
  for (const Muscle& m : spec.muscles) n.push_back(m.name);
  return n;
}

double total_mass(const ModelSpec& spec) {
  double m = 0;
  for (const Body& b : spec.bodies) m += b.mass;
  return m;
}

}  // namespace exo::model
