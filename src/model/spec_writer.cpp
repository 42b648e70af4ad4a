// Writing a ModelSpec back as a config tree (model_spec.h, to_node), every number with 17 significant digits, so
// that reading the tree again gives the same spec.
#include <cstdio>

#include "model/model_spec.h"

namespace exo::model {
namespace {

/* Builders for to_node (marks are empty: the tree is generated, not read). */
Node num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return Node::make_scalar(buf, false, {}, "");
}
Node str(const std::string& v) { return Node::make_scalar(v, true, {}, ""); }
Node word(const std::string& v) { return Node::make_scalar(v, false, {}, ""); }
Node boolean(bool v) { return Node::make_scalar(v ? "true" : "false", false, {}, ""); }
Node vec(const Vec3& v) {
  Node n = Node::make_sequence({}, "");
  for (double x : v) n.push_back(num(x));
  return n;
}
Node names(const std::vector<std::string>& v) {
  Node n = Node::make_sequence({}, "");
  for (const std::string& x : v) n.push_back(str(x));
  return n;
}
Node named_values(const std::vector<NamedValue>& v) {
  Node n = Node::make_map({}, "");
  for (const NamedValue& x : v) n.set(x.name, num(x.value));
  return n;
}
const char* joint_type_name(JointType t) {
  switch (t) {
    case JointType::kPlanar:
      return "planar";
    case JointType::kPin:
      return "pin";
    case JointType::kWeld:
      return "weld";
  }
  return "";
}

}  // namespace

Node to_node(const ModelSpec& spec) {
  Node root = Node::make_map({}, "");
  root.set("name", str(spec.name));
  root.set("sources", names(spec.sources));
  root.set("gravity", vec(spec.gravity));
  Node bodies = Node::make_sequence({}, "");
  for (const Body& b : spec.bodies) {
    Node n = Node::make_map({}, "");
    n.set("name", str(b.name));
    n.set("mass", num(b.mass));
    n.set("com", vec(b.com));
    n.set("inertia", vec(b.inertia));
    bodies.push_back(n);
  }
  root.set("bodies", bodies);
  Node joints = Node::make_sequence({}, "");
  for (const Joint& j : spec.joints) {
    Node n = Node::make_map({}, "");
    n.set("name", str(j.name));
    n.set("type", word(joint_type_name(j.type)));
    n.set("parent", str(j.parent));
    n.set("child", str(j.child));
    n.set("location_in_parent", vec(j.location_in_parent));
    n.set("location_in_child", vec(j.location_in_child));
    n.set("coordinates", names(j.coordinates));
    joints.push_back(n);
  }
  root.set("joints", joints);
  Node coordinates = Node::make_sequence({}, "");
  for (const Coordinate& c : spec.coordinates) {
    Node n = Node::make_map({}, "");
    n.set("name", str(c.name));
    n.set("joint", str(c.joint));
    n.set("kind", word(c.kind == CoordinateKind::kRotational ? "rotational" : "translational"));
    n.set("default", num(c.default_value));
    Node range = Node::make_sequence({}, "");
    range.push_back(num(c.range_min));
    range.push_back(num(c.range_max));
    n.set("range", range);
    coordinates.push_back(n);
  }
  root.set("coordinates", coordinates);
  Node limits = Node::make_sequence({}, "");
  for (const CoordinateLimit& l : spec.limits) {
    Node n = Node::make_map({}, "");
    n.set("name", str(l.name));
    n.set("coordinate", str(l.coordinate));
    n.set("model", word(l.model == LimitModel::kOpenSimCoordinateLimit ? "opensim" : "hyfydy"));
    n.set("lower", num(l.lower));
    n.set("upper", num(l.upper));
    n.set("lower_stiffness", num(l.lower_stiffness));
    n.set("upper_stiffness", num(l.upper_stiffness));
    n.set("damping", num(l.damping));
    n.set("transition", num(l.transition));
    n.set("enabled", boolean(l.enabled_by_default));
    limits.push_back(n);
  }
  root.set("limits", limits);
  Node muscles = Node::make_sequence({}, "");
  for (const Muscle& m : spec.muscles) {
    Node n = Node::make_map({}, "");
    n.set("name", str(m.name));
    n.set("max_isometric_force", num(m.max_isometric_force));
    n.set("optimal_fiber_length", num(m.optimal_fiber_length));
    n.set("tendon_slack_length", num(m.tendon_slack_length));
    n.set("pennation_angle", num(m.pennation_angle));
    n.set("max_contraction_velocity", num(m.max_contraction_velocity));
    n.set("activation_time_constant", num(m.activation_time_constant));
    n.set("deactivation_time_constant", num(m.deactivation_time_constant));
    n.set("minimum_activation", num(m.minimum_activation));
    n.set("fiber_damping", num(m.fiber_damping));
    Node path = Node::make_sequence({}, "");
    for (const PathPoint& p : m.path) {
      Node pt = Node::make_map({}, "");
      pt.set("body", str(p.body));
      pt.set("location", vec(p.location));
      path.push_back(pt);
    }
    n.set("path", path);
    muscles.push_back(n);
  }
  root.set("muscles", muscles);
  Node contact = Node::make_map({}, "");
  Node spheres = Node::make_sequence({}, "");
  for (const ContactSphere& s : spec.contact.spheres) {
    Node n = Node::make_map({}, "");
    n.set("name", str(s.name));
    n.set("body", str(s.body));
    n.set("location", vec(s.location));
    n.set("radius", num(s.radius));
    spheres.push_back(n);
  }
  contact.set("spheres", spheres);
  const ContactMaterial& cm = spec.contact.material;
  Node material = Node::make_map({}, "");
  material.set("stiffness", num(cm.stiffness));
  material.set("dissipation", num(cm.dissipation));
  material.set("static_friction", num(cm.static_friction));
  material.set("dynamic_friction", num(cm.dynamic_friction));
  material.set("viscous_friction", num(cm.viscous_friction));
  material.set("transition_velocity", num(cm.transition_velocity));
  contact.set("material", material);
  root.set("contact", contact);
  Node states = Node::make_sequence({}, "");
  for (const InitialState& s : spec.initial_states) {
    Node n = Node::make_map({}, "");
    n.set("name", str(s.name));
    n.set("source", str(s.source));
    n.set("values", named_values(s.values));
    n.set("velocities", named_values(s.velocities));
    if (!s.activations.empty()) n.set("activations", named_values(s.activations));
    states.push_back(n);
  }
  root.set("initial_states", states);
  root.reroot("");
  return root;
}

}  // namespace exo::model
