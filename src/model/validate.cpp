// Validation of a ModelSpec: names unique and resolvable, masses, inertias and muscle parameters positive and
// finite, joints forming a tree, limits ordered, initial states naming known coordinates and muscles.
#include <cmath>
#include <numbers>
#include <set>
#include <string>

#include "model/model_spec.h"

namespace exo::model {

namespace {

/* Checks that every name in `items` resolves in the model; reports the first that does not. */
template <typename F>
std::optional<std::string> check_names(const std::vector<NamedValue>& items,
                                       const std::string& what, F exists) {
  for (const NamedValue& v : items) {
    if (!exists(v.name)) return what + ": unknown name \"" + v.name + "\"";
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::string> validate(const ModelSpec& spec) {
  if (spec.name.empty()) return "empty model name";
  if (spec.bodies.empty()) return "no bodies";
  std::set<std::string> names;
  for (const Body& b : spec.bodies) {
    if (b.name == "ground") return "body \"ground\" is implicit and must not be listed";
    if (!names.insert(b.name).second) return "duplicate body \"" + b.name + "\"";
    if (!(b.mass > 0)) return "body \"" + b.name + "\": mass must be positive";
    for (double i : b.inertia) {
      if (!(i > 0)) return "body \"" + b.name + "\": inertia must be positive";
    }
  }
  /* Every body has exactly one joint whose parent comes earlier (a tree listed parents first). */
  std::set<std::string> placed{"ground"};
  std::set<std::string> joint_names;
  std::vector<std::string> joint_coordinates;
  for (const Body& b : spec.bodies) {
    const Joint* j = find_joint_of_child(spec, b.name);
    if (j == nullptr) return "body \"" + b.name + "\" has no joint";
    if (placed.count(j->parent) == 0) {
      return "joint \"" + j->name + "\": parent \"" + j->parent +
             "\" is not listed before its child";
    }
    placed.insert(b.name);
  }
  for (const Joint& j : spec.joints) {
    if (!joint_names.insert(j.name).second) return "duplicate joint \"" + j.name + "\"";
    if (find_body(spec, j.child) == nullptr)
      return "joint \"" + j.name + "\": unknown child \"" + j.child + "\"";
    if (j.parent != "ground" && find_body(spec, j.parent) == nullptr) {
      return "joint \"" + j.name + "\": unknown parent \"" + j.parent + "\"";
    }
    int count = 0;
    for (const Joint& k : spec.joints) count += k.child == j.child ? 1 : 0;
    if (count != 1)
      return "body \"" + j.child + "\" is the child of " + std::to_string(count) + " joints";
    std::size_t expected = j.type == JointType::kPlanar ? 3 : j.type == JointType::kPin ? 1 : 0;
    if (j.coordinates.size() != expected)
      return "joint \"" + j.name + "\": wrong number of coordinates";
    for (const std::string& c : j.coordinates) joint_coordinates.push_back(c);
  }
  std::set<std::string> coordinate_names;
  for (const Coordinate& c : spec.coordinates) {
    if (!coordinate_names.insert(c.name).second) return "duplicate coordinate \"" + c.name + "\"";
    const Joint* j = nullptr;
    for (const Joint& k : spec.joints) j = k.name == c.joint ? &k : j;
    if (j == nullptr) return "coordinate \"" + c.name + "\": unknown joint \"" + c.joint + "\"";
    bool listed = false;
    for (std::size_t i = 0; i < j->coordinates.size(); ++i) {
      if (j->coordinates[i] != c.name) continue;
      listed = true;
      /* Planar: (tilt, tx, ty) = (rotational, translational, translational). */
      CoordinateKind want = (j->type == JointType::kPlanar && i > 0)
                                ? CoordinateKind::kTranslational
                                : CoordinateKind::kRotational;
      if (c.kind != want)
        return "coordinate \"" + c.name + "\": wrong kind for its place in joint " + j->name;
    }
    if (!listed) return "coordinate \"" + c.name + "\" is not listed by joint \"" + c.joint + "\"";
    if (!(c.range_min < c.range_max)) return "coordinate \"" + c.name + "\": empty range";
  }
  if (coordinate_names.size() != joint_coordinates.size()) {
    return "the joints list " + std::to_string(joint_coordinates.size()) + " coordinates but " +
           std::to_string(coordinate_names.size()) + " are defined";
  }
  for (const std::string& c : joint_coordinates) {
    if (coordinate_names.count(c) == 0) return "joint coordinate \"" + c + "\" is not defined";
  }
  for (const CoordinateLimit& l : spec.limits) {
    if (find_coordinate_index(spec, l.coordinate) < 0) {
      return "limit \"" + l.name + "\": unknown coordinate \"" + l.coordinate + "\"";
    }
    if (!(l.lower < l.upper)) return "limit \"" + l.name + "\": lower must be below upper";
    if (l.model == LimitModel::kOpenSimCoordinateLimit && !(l.transition > 0)) {
      return "limit \"" + l.name + "\": transition must be positive";
    }
  }
  std::set<std::string> muscle_names;
  for (const Muscle& m : spec.muscles) {
    if (!muscle_names.insert(m.name).second) return "duplicate muscle \"" + m.name + "\"";
    std::string p = "muscle \"" + m.name + "\": ";
    if (!(m.max_isometric_force > 0)) return p + "max_isometric_force must be positive";
    if (!(m.optimal_fiber_length > 0)) return p + "optimal_fiber_length must be positive";
    if (!(m.tendon_slack_length > 0)) return p + "tendon_slack_length must be positive";
    if (!(m.pennation_angle >= 0 && m.pennation_angle < std::numbers::pi / 2))
      return p + "pennation_angle outside [0, π/2)";
    if (!(m.max_contraction_velocity > 0)) return p + "max_contraction_velocity must be positive";
    if (!(m.activation_time_constant > 0) || !(m.deactivation_time_constant > 0)) {
      return p + "activation time constants must be positive";
    }
    if (!(m.minimum_activation >= 0 && m.minimum_activation < 1))
      return p + "minimum_activation outside [0, 1)";
    if (!(m.fiber_damping > 0))
      return p + "fiber_damping must be positive (the fibre-velocity solve needs it)";
    if (m.path.size() < 2) return p + "fewer than 2 path points";
    for (const PathPoint& pt : m.path) {
      if (find_body(spec, pt.body) == nullptr)
        return p + "path point on unknown body \"" + pt.body + "\"";
    }
  }
  for (const ContactSphere& s : spec.contact.spheres) {
    if (find_body(spec, s.body) == nullptr)
      return "contact sphere \"" + s.name + "\": unknown body";
    if (!(s.radius > 0)) return "contact sphere \"" + s.name + "\": radius must be positive";
  }
  const ContactMaterial& cm = spec.contact.material;
  if (!(cm.stiffness > 0) || !(cm.transition_velocity > 0) || cm.dissipation < 0 ||
      cm.static_friction < 0 || cm.dynamic_friction < 0 || cm.viscous_friction < 0) {
    return "contact material: stiffness and transition_velocity must be positive, the rest ≥ 0";
  }
  for (const InitialState& s : spec.initial_states) {
    auto coord = [&](const std::string& n) { return find_coordinate_index(spec, n) >= 0; };
    auto muscle = [&](const std::string& n) { return find_muscle(spec, n) != nullptr; };
    if (auto e = check_names(s.values, "initial state " + s.name + " values", coord)) return e;
    if (auto e = check_names(s.velocities, "initial state " + s.name + " velocities", coord))
      return e;
    if (auto e = check_names(s.activations, "initial state " + s.name + " activations", muscle))
      return e;
  }
  for (double g : spec.gravity) {
    if (!std::isfinite(g)) return "gravity must be finite";
  }
  return std::nullopt;
}

}  // namespace exo::model
