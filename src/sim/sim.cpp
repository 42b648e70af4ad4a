#include "sim/sim.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <set>

#include "core/error.h"
#include "model/kinematics.h"
#include "sim/sim_impl.h"
#include "sim/simbody.h"

namespace exo::sim {

using SimTK::MobilizedBody;
using SimTK::MobilizedBodyIndex;
using SimTK::SpatialVec;
using SimTK::Stage;
using SimTK::State;
using SimTK::Transform;
using SimTK::Vec3;
using SimTK::Vector;

namespace {

Vec3 to_simtk(const model::Vec3& v) { return Vec3(v[0], v[1], v[2]); }

/* Raw pointers into Simbody vectors: Vector::operator[] is a range-checked call in Debian's build.
 */
const double* raw(const Vector& v) { return v.size() ? &v[0] : nullptr; }
double* raw(Vector& v) { return v.size() ? &v[0] : nullptr; }

/* OpenSim's smooth step (SimTK::stepUp) from 0 at x0 to 1 at x1. */
double smooth_step(double x, double x0, double x1) {
  if (x <= x0) return 0;
  if (x >= x1) return 1;
  return SimTK::stepUp((x - x0) / (x1 - x0));
}

/* Adds a force F (ground) at the ground point p to body b's spatial force about its origin. */
void add_point_force(SimTK::Vector_<SpatialVec>& body_forces, MobilizedBodyIndex b,
                     const Vec3& origin, const Vec3& p, const Vec3& f) {
  SpatialVec& sv = body_forces[b];
  sv[0] += (p - origin) % f;
  sv[1] += f;
}

/* The muscles: one Force::Custom, activation and normalised fibre length as z states, tendon force
   applied along the straight path segments at the path points. */
class MuscleForce : public SimTK::Force::Custom::Implementation {
 public:
  MuscleForce(const Model::Impl& m, TopologyIndices& idx) : m_(m), idx_(idx) {}

  void realizeTopology(State& s) const override {
    const int n = static_cast<int>(m_.muscles.size());
    Vector z(2 * n);
    for (int i = 0; i < n; ++i) {
      z[i] = 0.05;
      z[n + i] = 1.0;
    }
    TopologyIndices& idx = idx_;
    idx.forces_subsystem = m_.forces.getMySubsystemIndex();
    idx.z0 = s.allocateZ(idx.forces_subsystem, z);
    Vector controls(n + kNumExo, 0.0);
    for (int i = 0; i < n; ++i) controls[i] = 0.05;
    idx.controls = s.allocateDiscreteVariable(idx.forces_subsystem, Stage::Dynamics,
                                              new SimTK::Value<Vector>(controls));
  }

  void calcForce(const State& s, SimTK::Vector_<SpatialVec>& body_forces, SimTK::Vector_<Vec3>&,
                 Vector&) const override {
    const int n = static_cast<int>(m_.muscles.size());
    const auto sx = m_.idx.forces_subsystem;
    double* zdot = raw(s.updZDot(sx)) + m_.idx.z0;
    if (!m_.options.muscles) {
      for (int i = 0; i < 2 * n; ++i) zdot[i] = 0;
      return;
    }
    /* One pass: body transforms, z and controls are fetched once per evaluation. */
    Transform X[kMaxBodies];
    m_.body_transforms(s, X);
    const double* z = raw(s.getZ(sx)) + m_.idx.z0;
    const double* c = m_.controls(s);
    Vec3 pts[kMaxPathPoints];
    for (int i = 0; i < n; ++i) {
      const MuscleData& md = m_.muscles[i];
      const MuscleEval e = m_.eval_muscle(X, z, c, i, pts);
      zdot[i] = muscle::compute_activation_derivative(md.activation, e.excitation, e.activation);
      zdot[n + i] = e.out.fiber_velocity / md.params.optimal_fiber_length;
      const double f = e.out.tendon_force;
      if (f == 0) continue;
      for (std::size_t k = 0; k + 1 < md.points.size(); ++k) {
        const MobilizedBodyIndex b0 = md.points[k].body, b1 = md.points[k + 1].body;
        if (int(b0) == int(b1))
          continue;  // a segment within one body exerts no net force or moment on it
        const Vec3 d = pts[k + 1] - pts[k];
        const Vec3 fv = (f / d.norm()) * d;
        add_point_force(body_forces, b0, X[b0].p(), pts[k], fv);
        add_point_force(body_forces, b1, X[b1].p(), pts[k + 1], -fv);
      }
    }
  }

  SimTK::Real calcPotentialEnergy(const State&) const override { return 0; }

 private:
  const Model::Impl& m_;
  TopologyIndices& idx_;  // written once, in realizeTopology while the Model is built
};

/* Hunt-Crossley sphere-plane contact for all foot spheres (src/contact kernel). */
class ContactForce : public SimTK::Force::Custom::Implementation {
 public:
  ContactForce(const Model::Impl& m) : m_(m) {}
  void calcForce(const State& s, SimTK::Vector_<SpatialVec>& body_forces, SimTK::Vector_<Vec3>&,
                 Vector&) const override {
    for (std::size_t k = 0; k < m_.spheres.size(); ++k) {
      const contact::ContactForce c = m_.eval_sphere(s, static_cast<int>(k));
      if (!c.in_contact) continue;
      const MobilizedBodyIndex b = m_.spheres[k].center.body;
      const Vec3 origin = m_.matter.getMobilizedBody(b).getBodyTransform(s).p();
      add_point_force(body_forces, b, origin, Vec3(c.point[0], c.point[1], c.point[2]),
                      Vec3(c.force[0], c.force[1], c.force[2]));
    }
  }
  SimTK::Real calcPotentialEnergy(const State&) const override { return 0; }

 private:
  const Model::Impl& m_;
};

/* Coordinate-limit torques and the four exo motors, both as mobility forces: a generalized force on
   a pin is an equal and opposite torque on parent and child. */
class JointForce : public SimTK::Force::Custom::Implementation {
 public:
  JointForce(const Model::Impl& m) : m_(m) {}
  void calcForce(const State& s, SimTK::Vector_<SpatialVec>&, SimTK::Vector_<Vec3>&,
                 Vector& mob_forces) const override {
    double* f = raw(mob_forces);
    for (std::size_t j = 0; j < m_.limits.size(); ++j)
      f[m_.u_index[m_.limits[j].coord]] += m_.eval_limit(s, static_cast<int>(j));
    for (int e = 0; e < kNumExo; ++e) f[m_.u_index[m_.exo_coord[e]]] += m_.eval_exo(s, e);
  }
  SimTK::Real calcPotentialEnergy(const State&) const override { return 0; }

 private:
  const Model::Impl& m_;
};

int coordinate_slot(const std::string& name) {
  for (int i = 0; i < kNumCoords; ++i)
    if (name == kCoordinateNames[i]) return i;
  return -1;
}

}  // namespace

/* ---------------------------------------------------------------- Model::Impl evaluation */

void Model::Impl::body_transforms(const State& s, Transform* X) const {
  for (MobilizedBodyIndex b : bodies) X[b] = matter.getMobilizedBody(b).getBodyTransform(s);
}

const double* Model::Impl::controls(const State& s) const {
  return raw(
      SimTK::Value<Vector>::downcast(s.getDiscreteVariable(idx.forces_subsystem, idx.controls))
          .get());
}

void Model::Impl::path_points(const Transform* X, int i, Vec3* out) const {
  const MuscleData& md = muscles[i];
  for (std::size_t k = 0; k < md.points.size(); ++k) out[k] = X[md.points[k].body] * md.points[k].p;
}

MuscleEval Model::Impl::eval_muscle(const Transform* X, const double* z, const double* c, int i,
                                    Vec3* pts) const {
  const int n = static_cast<int>(muscles.size());
  const MuscleData& md = muscles[i];
  path_points(X, i, pts);
  MuscleEval e;
  for (std::size_t k = 0; k + 1 < md.points.size(); ++k)
    e.mtu_length += (pts[k + 1] - pts[k]).norm();
  e.excitation = muscle::clamp_activation(md.activation, c[i]);
  e.activation = muscle::clamp_activation(md.activation, z[i]);
  e.out = muscle::compute_muscle_output(md.params, e.mtu_length, 0.0,
                                        z[n + i] * md.params.optimal_fiber_length, e.activation);
  return e;
}

MuscleEval Model::Impl::eval_muscle(const State& s, int i) const {
  Transform X[kMaxBodies];
  body_transforms(s, X);
  Vec3 pts[kMaxPathPoints];
  return eval_muscle(X, raw(s.getZ(idx.forces_subsystem)) + idx.z0, controls(s), i, pts);
}

contact::ContactForce Model::Impl::eval_sphere(const State& s, int k) const {
  const SphereData& sd = spheres[k];
  const MobilizedBody& mb = matter.getMobilizedBody(sd.center.body);
  const Transform& X = mb.getBodyTransform(s);
  const SpatialVec& V = mb.getBodyVelocity(s);
  const Vec3 c = X * sd.center.p;
  const Vec3 v = V[1] + V[0] % (c - X.p());
  contact::SphereState ss;
  ss.center = {c[0], c[1], c[2]};
  ss.velocity = {v[0], v[1], v[2]};
  ss.angular_velocity = {V[0][0], V[0][1], V[0][2]};
  return contact::compute_sphere_plane_force(contact, sd.radius, ss);
}

double Model::Impl::eval_limit(const State& s, int j, double* dtau_du) const {
  const LimitData& l = limits[j];
  const double q = raw(s.getQ())[q_index[l.coord]];
  const double u = raw(s.getU())[u_index[l.coord]];
  const model::CoordinateLimit& p = l.spec;
  double unused = 0;
  double& slope = dtau_du ? *dtau_du : unused;
  slope = 0;
  if (p.model == model::LimitModel::kHyfydy) {
    /* Hyfydy planar_joint_force_pnld: τ = −k θ (1 + d ω), θ beyond the limit. */
    if (q > p.upper) {
      if (1 + p.damping * u > 0) slope = -p.upper_stiffness * (q - p.upper) * p.damping;
      return -p.upper_stiffness * (q - p.upper) * std::max(0.0, 1 + p.damping * u);
    }
    if (q < p.lower) {
      if (1 - p.damping * u > 0) slope = p.lower_stiffness * (q - p.lower) * p.damping;
      return -p.lower_stiffness * (q - p.lower) * std::max(0.0, 1 - p.damping * u);
    }
    return 0;
  }
  /* OpenSim3 CoordinateLimitForce (model-spec §1.3). */
  const double w = std::max(p.transition, 1e-12);
  const double k_up = p.upper_stiffness * smooth_step(q, p.upper, p.upper + w);
  const double k_low = p.lower_stiffness * (1 - smooth_step(q, p.lower - w, p.lower));
  double tau = -k_up * (q - p.upper) + k_low * (p.lower - q);
  double dscale = 0;
  if (p.upper_stiffness > 0) dscale += k_up / p.upper_stiffness;
  if (p.lower_stiffness > 0) dscale += k_low / p.lower_stiffness;
  tau -= p.damping * dscale * u;
  slope = -p.damping * dscale;
  return tau;
}

double Model::Impl::eval_exo(const State& s, int m) const {
  const double cmd = controls(s)[muscles.size() + m];
  return std::clamp(cmd, -options.exo_torque_limit, options.exo_torque_limit);
}

/* ---------------------------------------------------------------- options */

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

SimOptions make_sim_options(const Node& node) {
  SimOptions o;
  if (node.is_null()) return o;
  if (!node.is_map()) node.fail("expected a map of sim options, got " + node.describe());
  for (const Node::Entry& e : node.entries()) {
    const Node& v = e.value;
    const std::string& k = e.key;
    if (k == "integrator") {
      const auto kind = find_integrator_kind(v.as_string());
      if (!kind) v.fail("expected " + integrator_kind_names() + ", got " + v.describe());
      o.integrator = *kind;
    } else if (k == "accuracy")
      o.accuracy = v.as_double();
    else if (k == "max_step")
      o.max_step = v.as_double();
    else if (k == "fixed_step")
      o.fixed_step = v.as_double();
    else if (k == "control_step")
      o.control_step = v.as_double();
    else if (k == "muscles")
      o.muscles = v.as_bool();
    else if (k == "contact")
      o.contact = v.as_bool();
    else if (k == "knee_limits")
      o.knee_limits = v.as_bool();
    else if (k == "hip_ankle_limits")
      o.hip_ankle_limits = v.as_bool();
    else if (k == "exo_torque_limit")
      o.exo_torque_limit = v.as_double();
    else if (k == "fall_com_fraction")
      o.fall_com_fraction = v.as_double();
    else if (k == "max_speed")
      o.max_speed = v.as_double();
    else if (k == "metabolic_model") {
      const std::string& m = v.as_string();
      if (m == "wang2012")
        o.metabolic_model = MetabolicModel::kWang2012;
      else if (m == "uchida2016")
        o.metabolic_model = MetabolicModel::kUchida2016;
      else
        v.fail("expected wang2012 or uchida2016, got " + v.describe());
    } else {
      throw InputError(e.key_mark, join_path(node.path(), k), "unknown sim option");
    }
  }
  if (auto err = o.validate()) node.fail(*err);
  return o;
}

/* ---------------------------------------------------------------- Model */

Pose make_pose(const model::ModelSpec& spec, const model::InitialState& state) {
  Pose p;
  for (int i = 0; i < kNumCoords; ++i) {
    const int ci = model::find_coordinate_index(spec, kCoordinateNames[i]);
    if (ci >= 0) p.q[i] = spec.coordinates[ci].default_value;
  }
  auto put = [&](const std::vector<model::NamedValue>& vals, std::array<double, kNumCoords>& out) {
    for (const auto& nv : vals) {
      const int slot = coordinate_slot(nv.name);
      if (slot < 0)
        throw InputError(state.source.empty() ? state.name : state.source,
                         nv.name + ": not a coordinate of the model");
      out[slot] = nv.value;
    }
  };
  put(state.values, p.q);
  put(state.velocities, p.u);
  return p;
}

namespace {

/* Builds the Simbody System of `m` (a fresh Impl) from a spec and options. */
void build_system(Model::Impl& m, const model::ModelSpec& spec, const SimOptions& options) {
  if (auto err = options.validate()) throw InputError("sim options", *err);
  if (auto err = model::validate(spec))
    throw InputError(spec.name.empty() ? "model" : spec.name, *err);
  m.spec = spec;
  m.options = options;

  /* Merge welded bodies into their parents: every spec body maps to (Simbody body root, offset). */
  struct Mapped {
    std::string root;
    Vec3 offset{
        0, 0, 0};  // spec body frame origin in the root body's frame (all joint orientations are 0)
  };
  std::map<std::string, Mapped> mapped;
  mapped["ground"] = {"ground", Vec3(0)};
  std::map<std::string, const model::Joint*> joint_of;
  for (const auto& b : spec.bodies) {
    const model::Joint* j = model::find_joint_of_child(spec, b.name);
    if (!j) throw InputError(spec.name, "body " + b.name + ": no joint has it as child");
    joint_of[b.name] = j;
    if (!mapped.count(j->parent))
      throw InputError(spec.name, "joint " + j->name + ": parent listed after child");
    if (j->type == model::JointType::kWeld) {
      const Mapped& pm = mapped[j->parent];
      if (pm.root == "ground")
        throw InputError(spec.name, "joint " + j->name + ": weld to ground not supported");
      mapped[b.name] = {
          pm.root, pm.offset + to_simtk(j->location_in_parent) - to_simtk(j->location_in_child)};
    } else {
      mapped[b.name] = {b.name, Vec3(0)};
    }
  }
  /* Mass properties of each Simbody body about its origin (welded children included). */
  std::map<std::string, double> mass;
  std::map<std::string, Vec3> first_moment;
  std::map<std::string, SimTK::Inertia> inertia;
  for (const auto& b : spec.bodies) {
    const Mapped& mp = mapped[b.name];
    const Vec3 com = mp.offset + to_simtk(b.com);
    const SimTK::Inertia central(b.inertia[0], b.inertia[1], b.inertia[2]);
    /* SimTK's default-constructed Vec3/Inertia are NaN in Debian's (debug) build: start from
     * explicit zeros. */
    first_moment.try_emplace(mp.root, Vec3(0));
    inertia.try_emplace(mp.root, SimTK::Inertia(0));
    mass[mp.root] += b.mass;
    first_moment[mp.root] += b.mass * com;
    inertia[mp.root] += central.shiftFromMassCenter(com, b.mass);
  }
  /* Mobilizers. */
  std::map<std::string, MobilizedBody> mobod;
  mobod.emplace("ground", m.matter.Ground());
  std::map<std::string, std::pair<MobilizedBodyIndex, int>>
      coord_mob;  // coordinate -> (mobod, q within it)
  for (const auto& b : spec.bodies) {
    const model::Joint* j = joint_of[b.name];
    if (j->type == model::JointType::kWeld) continue;
    const Mapped& pm = mapped[j->parent];
    MobilizedBody& parent = mobod.at(pm.root);
    const double mb = mass[b.name];
    const Vec3 com = mb > 0 ? first_moment[b.name] / mb : Vec3(0);
    const SimTK::MassProperties mp(mb, com, inertia[b.name]);
    const Transform X_PF(pm.offset + to_simtk(j->location_in_parent));
    const Transform X_BM(to_simtk(j->location_in_child));
    if (j->type == model::JointType::kPlanar) {
      if (j->coordinates.size() != 3)
        throw InputError(spec.name, "joint " + j->name + ": planar needs 3 coordinates");
      MobilizedBody::Planar pl(parent, X_PF, SimTK::Body::Rigid(mp), X_BM);
      mobod.emplace(b.name, pl);
    } else {
      if (j->coordinates.size() != 1)
        throw InputError(spec.name, "joint " + j->name + ": pin needs 1 coordinate");
      MobilizedBody::Pin pin(parent, X_PF, SimTK::Body::Rigid(mp), X_BM);
      mobod.emplace(b.name, pin);
    }
    for (std::size_t k = 0; k < j->coordinates.size(); ++k)
      coord_mob[j->coordinates[k]] = {mobod.at(b.name).getMobilizedBodyIndex(),
                                      static_cast<int>(k)};
    m.bodies.push_back(mobod.at(b.name).getMobilizedBodyIndex());
    if (int(m.bodies.back()) >= kMaxBodies)
      throw InputError(spec.name, "too many bodies for src/sim");
  }
  for (int i = 0; i < kNumCoords; ++i)
    if (!coord_mob.count(kCoordinateNames[i]))
      throw InputError(
          spec.name, std::string("coordinate ") + kCoordinateNames[i] + ": missing from the model");
  for (const auto& [name, mp] : mapped)
    if (mp.root != "ground") m.body_index[name] = mobod.at(mp.root).getMobilizedBodyIndex();
  auto station = [&](const std::string& body, const model::Vec3& p) {
    auto it = mapped.find(body);
    if (it == mapped.end() || it->second.root == "ground")
      throw InputError(spec.name, "unknown body " + body);
    return Station{mobod.at(it->second.root).getMobilizedBodyIndex(),
                   it->second.offset + to_simtk(p)};
  };
  m.mass = model::total_mass(spec);
  /* The torso COM (trunk velocity); falls back to the pelvis COM if the model has no torso body. */
  if (const model::Body* t = model::find_body(spec, "torso"))
    m.torso_com = station("torso", t->com);
  else
    m.torso_com = station(spec.bodies.front().name, spec.bodies.front().com);

  if (const model::Body* pb = model::find_body(spec, "pelvis"))
    m.pelvis_com = station("pelvis", pb->com);
  else
    m.pelvis_com = station(spec.bodies.front().name, spec.bodies.front().com);
  for (int leg = 0; leg < 2; ++leg) {
    const model::Side side = leg == 0 ? model::Side::kRight : model::Side::kLeft;
    std::string foot;
    for (const auto& sp : spec.contact.spheres)
      if (sp.side == side) foot = sp.body;
    if (foot.empty())
      throw InputError(
          spec.name, std::string("no contact sphere on the ") + (leg ? "left" : "right") + " leg");
    m.foot_com[leg] = station(foot, model::find_body(spec, foot)->com);
  }

  /* Tree structure for crossed coordinates: each Simbody body's parent body and its joint's
   * coordinates. */
  std::map<std::string, std::string> parent_root;
  std::map<std::string, std::vector<std::string>> coords_of_root;
  for (const auto& b : spec.bodies) {
    const model::Joint* j = joint_of[b.name];
    if (j->type == model::JointType::kWeld) continue;
    parent_root[b.name] = mapped[j->parent].root;
    coords_of_root[b.name] = j->coordinates;
  }
  auto ancestors = [&](std::string r) {
    std::vector<std::string> chain{r};
    while (r != "ground") chain.push_back(r = parent_root.at(r));
    return chain;
  };

  /* Muscles. */
  for (const auto& mu : spec.muscles) {
    MuscleData md;
    md.name = mu.name;
    md.params.max_isometric_force = mu.max_isometric_force;
    md.params.optimal_fiber_length = mu.optimal_fiber_length;
    md.params.tendon_slack_length = mu.tendon_slack_length;
    md.params.pennation_angle = mu.pennation_angle;
    md.params.max_contraction_velocity = mu.max_contraction_velocity;
    md.params.fiber_damping = mu.fiber_damping;
    md.activation.activation_time_constant = mu.activation_time_constant;
    md.activation.deactivation_time_constant = mu.deactivation_time_constant;
    md.activation.minimum_activation = mu.minimum_activation;
    if (mu.path.size() < 2 || mu.path.size() > static_cast<std::size_t>(kMaxPathPoints))
      throw InputError(spec.name, "muscle " + mu.name + ": expected 2.." +
                                      std::to_string(kMaxPathPoints) + " path points");
    std::set<std::string> crossed;
    for (std::size_t k = 0; k < mu.path.size(); ++k) {
      md.points.push_back(station(mu.path[k].body, mu.path[k].location));
      if (k == 0) continue;
      /* Joints on the tree path between consecutive points' bodies. */
      const auto a = ancestors(mapped[mu.path[k - 1].body].root),
                 b = ancestors(mapped[mu.path[k].body].root);
      const std::set<std::string> sa(a.begin(), a.end()), sb(b.begin(), b.end());
      for (const auto& x : a)
        if (!sb.count(x)) crossed.insert(x);
      for (const auto& x : b)
        if (!sa.count(x)) crossed.insert(x);
    }
    for (int i = 0; i < kNumCoords; ++i)
      for (const auto& r : crossed)
        for (const auto& c : coords_of_root[r])
          if (c == kCoordinateNames[i]) {
            md.crossed.push_back(c);
            md.crossed_index.push_back(i);
          }
    m.muscles.push_back(std::move(md));
  }

  /* Contact. */
  const auto& mat = spec.contact.material;
  m.contact.stiffness = mat.stiffness;
  m.contact.dissipation = mat.dissipation;
  m.contact.static_friction = mat.static_friction;
  m.contact.dynamic_friction = mat.dynamic_friction;
  m.contact.viscous_friction = mat.viscous_friction;
  m.contact.transition_velocity = mat.transition_velocity;
  if (options.contact) {
    for (const auto& sp : spec.contact.spheres) {
      SphereData sd{station(sp.body, sp.location), sp.radius,
                    sp.side == model::Side::kLeft ? 1 : 0};
      if (sp.side == model::Side::kNone)
        throw InputError(spec.name, "contact sphere " + sp.name + ": no side");
      m.spheres.push_back(sd);
    }
  }

  /* Limits. */
  for (const auto& l : spec.limits) {
    const bool knee = l.coordinate.rfind("knee", 0) == 0;
    const bool on =
        l.enabled_by_default ? options.knee_limits : (options.hip_ankle_limits && !knee);
    if (!on) continue;
    LimitData ld{l, coordinate_slot(l.coordinate), -1};
    if (ld.coord < 0)
      throw InputError(spec.name, "limit " + l.name + ": unknown coordinate " + l.coordinate);
    for (int s = 0; s < 6; ++s)
      if (l.coordinate == kLimitCoordinateNames[s]) ld.out_slot = s;
    m.limits.push_back(ld);
  }
  for (int e = 0; e < kNumExo; ++e) m.exo_coord[e] = coordinate_slot(kExoCoordinateNames[e]);

  /* Forces. */
  const model::Vec3& g = spec.gravity;
  const Vec3 gv = options.gravity_scale * to_simtk(g);
  SimTK::Force::UniformGravity(m.forces, m.matter, gv);
  SimTK::Force::Custom(m.forces,
                       new MuscleForce(m, m.idx));  // the subsystem owns the implementations
  if (options.contact) SimTK::Force::Custom(m.forces, new ContactForce(m));
  SimTK::Force::Custom(m.forces, new JointForce(m));
  m.weight =
      m.mass * std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]) * std::abs(options.gravity_scale);

  m.system.realizeTopology();
  m.default_state = m.system.getDefaultState();
  for (int i = 0; i < kNumCoords; ++i) {
    const auto& [mbi, k] = coord_mob[kCoordinateNames[i]];
    const MobilizedBody& mb = m.matter.getMobilizedBody(mbi);
    m.q_index[i] = SimTK::QIndex(mb.getFirstQIndex(m.default_state) + k);
    m.u_index[i] = SimTK::UIndex(mb.getFirstUIndex(m.default_state) + k);
  }
}

}  // namespace

Model::Model(const model::ModelSpec& spec, const SimOptions& options)
    : impl_(std::make_unique<Impl>()) {
  build_system(*impl_, spec, options);
}

Model::~Model() = default;
const model::ModelSpec& Model::spec() const { return impl_->spec; }
const SimOptions& Model::options() const { return impl_->options; }
int Model::num_muscles() const { return static_cast<int>(impl_->muscles.size()); }
double Model::total_mass() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  State s = impl_->default_state;
  impl_->system.realize(s, Stage::Instance);
  return impl_->matter.calcSystemMass(s);
}
double Model::body_weight() const { return impl_->weight; }

/* ---------------------------------------------------------------- SimData */

namespace {

std::unique_ptr<SimTK::Integrator> make_integrator(const Model::Impl& m) {
  const SimOptions& o = m.options;
  std::unique_ptr<SimTK::Integrator> in;
  switch (o.integrator) {
    case IntegratorKind::kSemiExplicitEuler2:
      in = std::make_unique<SimTK::SemiExplicitEuler2Integrator>(m.system);
      break;
    case IntegratorKind::kSemiExplicitEuler:
      in = std::make_unique<SimTK::SemiExplicitEulerIntegrator>(m.system, o.fixed_step);
      break;
    case IntegratorKind::kRungeKuttaMerson:
      in = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(m.system);
      break;
    case IntegratorKind::kRungeKutta3:
      in = std::make_unique<SimTK::RungeKutta3Integrator>(m.system);
      break;
    case IntegratorKind::kSymplecticEuler:
    case IntegratorKind::kSemiImplicitEuler:
      return nullptr;  // our own loop (advance_fixed_step)
  }
  if (o.integrator != IntegratorKind::kSemiExplicitEuler) {
    in->setAccuracy(o.accuracy);
    in->setMaximumStepSize(std::min(o.max_step, o.control_step));
  }
  in->setAllowInterpolation(false);
  in->setProjectEveryStep(false);
  return in;
}

Vector& upd_controls(const Model::Impl& m, State& s) {
  return SimTK::Value<Vector>::updDowncast(
             s.updDiscreteVariable(m.idx.forces_subsystem, m.idx.controls))
      .upd();
}

bool state_is_sane(const Model::Impl& m, const State& s) {
  const Vector& q = s.getQ();
  const Vector& u = s.getU();
  const Vector& z = s.getZ();
  const double* pq = raw(q);
  const double* pu = raw(u);
  const double* pz = raw(z);
  for (int i = 0; i < q.size(); ++i)
    if (!std::isfinite(pq[i])) return false;
  for (int i = 0; i < u.size(); ++i)
    if (!std::isfinite(pu[i]) || std::abs(pu[i]) > m.options.max_speed) return false;
  for (int i = 0; i < z.size(); ++i)
    if (!std::isfinite(pz[i])) return false;
  return true;
}

void fill_outputs(const Model::Impl& m, const State& s, StepOutputs& o) {
  const int n = static_cast<int>(m.muscles.size());
  m.system.realize(s, Stage::Velocity);
  o.time = s.getTime();
  const double* q = raw(s.getQ());
  const double* u = raw(s.getU());
  for (int i = 0; i < kNumCoords; ++i) {
    o.observation[i] = q[m.q_index[i]];
    o.observation[kNumCoords + i] = u[m.u_index[i]];
  }
  const Vec3 com = m.matter.calcSystemMassCenterLocationInGround(s);
  const Vec3 vcom = m.matter.calcSystemMassCenterVelocityInGround(s);
  const Vec3 vt =
      m.matter.getMobilizedBody(m.torso_com.body).findStationVelocityInGround(s, m.torso_com.p);
  const Vec3 pc =
      m.matter.getMobilizedBody(m.pelvis_com.body).findStationLocationInGround(s, m.pelvis_com.p);
  const Vec3 fr =
      m.matter.getMobilizedBody(m.foot_com[0].body).findStationLocationInGround(s, m.foot_com[0].p);
  const Vec3 fl =
      m.matter.getMobilizedBody(m.foot_com[1].body).findStationLocationInGround(s, m.foot_com[1].p);
  for (int k = 0; k < 3; ++k) {
    o.pelvis_com[k] = pc[k];
    o.foot_com_r[k] = fr[k];
    o.foot_com_l[k] = fl[k];
    o.com_position[k] = com[k];
    o.com_velocity[k] = vcom[k];
    o.trunk_velocity[k] = vt[k];
  }
  std::array<double, 3>* grf[2] = {&o.grf_r, &o.grf_l};
  std::array<double, 3>* cop[2] = {&o.cop_r, &o.cop_l};
  double moment[2][2] = {{0, 0}, {0, 0}};  // Σ x·Fy, Σ z·Fy per leg
  for (int leg = 0; leg < 2; ++leg) *grf[leg] = {0, 0, 0}, *cop[leg] = {0, 0, 0};
  for (std::size_t k = 0; k < m.spheres.size(); ++k) {
    const contact::ContactForce c = m.eval_sphere(s, static_cast<int>(k));
    if (!c.in_contact) continue;
    const int leg = m.spheres[k].leg;
    for (int d = 0; d < 3; ++d) (*grf[leg])[d] += c.force[d];
    moment[leg][0] += c.point[0] * c.force[1];
    moment[leg][1] += c.point[2] * c.force[1];
  }
  for (int leg = 0; leg < 2; ++leg)
    if ((*grf[leg])[1] > 0)
      *cop[leg] = {moment[leg][0] / (*grf[leg])[1], 0, moment[leg][1] / (*grf[leg])[1]};
  o.limit_torque = {};
  for (std::size_t j = 0; j < m.limits.size(); ++j)
    if (m.limits[j].out_slot >= 0)
      o.limit_torque[m.limits[j].out_slot] += m.eval_limit(s, static_cast<int>(j));
  for (int e = 0; e < kNumExo; ++e) o.exo_torque[e] = m.eval_exo(s, e);
  for (auto* v : {&o.excitation, &o.activation, &o.fiber_length, &o.mtu_length, &o.force,
                  &o.norm_length, &o.norm_velocity, &o.metabolic_power})
    v->assign(n, 0.0);
  const bool wang = m.options.metabolic_model == MetabolicModel::kWang2012;
  o.metabolic_total =
      wang ? muscle::wang2012_basal_power(m.mass) : muscle::uchida2016_basal_power(m.mass);
  for (int i = 0; i < n; ++i) {
    const MuscleData& md = m.muscles[i];
    const MuscleEval e = m.eval_muscle(s, i);
    const muscle::MuscleSensors sn = muscle::compute_sensors(md.params, e.out);
    o.excitation[i] = e.excitation;
    o.activation[i] = e.activation;
    o.fiber_length[i] = e.out.fiber_length;
    o.mtu_length[i] = e.mtu_length;
    o.force[i] = sn.force;
    o.norm_length[i] = sn.length;
    o.norm_velocity[i] = sn.velocity;
    muscle::MetabolicInput in;
    in.max_isometric_force = md.params.max_isometric_force;
    in.optimal_fiber_length = md.params.optimal_fiber_length;
    in.max_contraction_velocity = md.params.max_contraction_velocity;
    in.excitation = e.excitation;
    in.activation = e.activation;
    in.fiber_length = e.out.fiber_length;
    in.fiber_velocity = e.out.fiber_velocity;
    in.force = e.out.tendon_force;
    in.active_fiber_force = e.out.active_fiber_force;
    in.active_force_length = e.out.active_force_length;
    o.metabolic_power[i] = !m.options.muscles ? 0.0
                           : wang             ? muscle::compute_wang2012_power(m.metabolic, in)
                                              : muscle::compute_uchida2016_power(m.metabolic, in);
    o.metabolic_total += o.metabolic_power[i];
  }
}

constexpr int kMaxU = 32;  // most mobilities our fixed-step loops handle
using DenseMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxU, kMaxU>;
using DenseVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxU, 1>;

/* D = ∂f/∂u (nu × nu, Simbody's u order) of the velocity-dependent forces at s (realized to
   Velocity): Σ Jᵀ·(∂F/∂v)·J over the spheres in contact (J: the Jacobian of the contact point's
   velocity, from the carrying body's frame Jacobian in `frames`, computed there when missing) and
   the limit torques' ∂τ/∂u on the diagonal. False when nothing damps (D = 0: flight, no limit). */
bool damping_matrix(const Model::Impl& m, const State& s, SimData::Impl::FrameJacobians& frames,
                    DenseMatrix& D) {
  const int nu = s.getNU();
  D.setZero(nu, nu);
  bool damped = false;
  for (std::size_t k = 0; k < m.spheres.size(); ++k) {
    const contact::ContactForce c = m.eval_sphere(s, static_cast<int>(k));
    if (!c.in_contact) continue;
    const auto C =
        contact::compute_sphere_plane_force_velocity_jacobian(m.contact, m.spheres[k].radius, c);
    /* The body's frame Jacobian at its origin (rows ω then v, ground axes); the contact point's
       velocity rows are v − [r×]·ω, r = point − origin. */
    const MobilizedBodyIndex b = m.spheres[k].center.body;
    SimData::Impl::FrameJacobian& F = frames[b];
    if (!F.valid) {
      m.matter.calcFrameJacobian(s, b, Vec3(0), F.J);
      F.origin = m.matter.getMobilizedBody(b).getBodyTransform(s).p();
      F.valid = true;
    }
    const SimTK::Matrix& JF = F.J;  // 6 × nu
    const Vec3 r = Vec3(c.point[0], c.point[1], c.point[2]) - F.origin;
    double Jp[3][kMaxU], CJ[3][kMaxU];
    for (int j = 0; j < nu; ++j) {
      const double wx = JF(0, j), wy = JF(1, j), wz = JF(2, j);
      Jp[0][j] = JF(3, j) - (r[1] * wz - r[2] * wy);
      Jp[1][j] = JF(4, j) - (r[2] * wx - r[0] * wz);
      Jp[2][j] = JF(5, j) - (r[0] * wy - r[1] * wx);
    }
    for (int a = 0; a < 3; ++a)
      for (int j = 0; j < nu; ++j)
        CJ[a][j] = C[a][0] * Jp[0][j] + C[a][1] * Jp[1][j] + C[a][2] * Jp[2][j];
    for (int i = 0; i < nu; ++i)
      for (int j = 0; j < nu; ++j)
        D(i, j) += Jp[0][i] * CJ[0][j] + Jp[1][i] * CJ[1][j] + Jp[2][i] * CJ[2][j];
    damped = true;
  }
  for (std::size_t j = 0; j < m.limits.size(); ++j) {
    double slope = 0;
    m.eval_limit(s, static_cast<int>(j), &slope);
    if (slope == 0) continue;
    const int ui = m.u_index[m.limits[j].coord];
    D(ui, ui) += slope;
    damped = true;
  }
  return damped;
}

/* kSemiImplicitEuler's velocity step: replaces du = h·u̇ (explicit) by the solution of
   (M − h·D)·du = h·M·u̇ (one linearization, no iteration: linearly implicit Euler in u). M and the
   frame Jacobians are refreshed when `refresh` (the first step of a control step) and reused for
   the others: any approximation of them keeps the step consistent (du → h·u̇ as h → 0; a
   W-method), and they change slowly with q. No-op when nothing damps (flight). */
void implicit_velocity_step(const Model::Impl& m, SimData::Impl& d, const State& s, double h,
                            bool refresh, double* du) {
  const int nu = s.getNU();
  if (refresh || d.mass_matrix.nrow() != nu) {
    m.matter.calcM(s, d.mass_matrix);
    for (auto& f : d.frame_jacobians) f.valid = false;
  }
  DenseMatrix D;
  if (!damping_matrix(m, s, d.frame_jacobians, D)) return;
  DenseMatrix A(nu, nu);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nu; ++j) A(i, j) = d.mass_matrix(i, j);
  const DenseVector rhs = A * Eigen::Map<const DenseVector>(du, nu);
  A -= h * D;
  Eigen::Map<DenseVector>(du, nu) = A.partialPivLu().solve(rhs);
}

/* Our fixed-step loops (kSymplecticEuler, kSemiImplicitEuler): advance d.own to t_next in n equal
   steps of about fixed_step (the options make control_step a whole multiple of it): u += du and
   z += h·ż from one realization (du = h·u̇, or its semi-implicit correction), then
   q += h·N(q)·u with the new speeds — the scheme of Simbody's SemiExplicitEulerIntegrator, without
   its per-step state copies, projections and event bookkeeping. False as soon as the state is not
   sane. */
bool advance_fixed_step(SimData::Impl& d, double t_next) {
  const Model::Impl& m = *d.sys;
  const bool implicit = m.options.integrator == IntegratorKind::kSemiImplicitEuler;
  State& s = d.own;
  const int nq = s.getNQ(), nu = s.getNU(), nz = s.getNZ();
  constexpr int kMaxZ = 64;
  EXO_DEMAND(nu <= kMaxU && nz <= kMaxZ, "fixed-step loop: state larger than its buffers");
  const double t0 = s.getTime();
  const long n = std::max(1L, std::lround((t_next - t0) / m.options.fixed_step));
  const double h = (t_next - t0) / static_cast<double>(n);
  Vector qdot(nq);
  double du[kMaxU], dz[kMaxZ];
  for (long k = 1; k <= n; ++k) {
    m.system.realize(s, Stage::Acceleration);
    ++d.own_evaluations;
    const double* ud = raw(s.getUDot());
    const double* zd = raw(s.getZDot());
    for (int i = 0; i < nu; ++i) du[i] = h * ud[i];
    for (int i = 0; i < nz; ++i) dz[i] = h * zd[i];
    if (implicit) implicit_velocity_step(m, d, s, h, k == 1, du);
    double* u = raw(s.updU());  // invalidates Velocity and above; q-dependent kinematics stay
    for (int i = 0; i < nu; ++i) u[i] += du[i];
    if (nz > 0) {
      double* z = raw(s.updZ());
      for (int i = 0; i < nz; ++i) z[i] += dz[i];
    }
    m.matter.multiplyByN(s, false, s.getU(), qdot);  // N at the old q
    double* q = raw(s.updQ());
    const double* pqd = raw(qdot);
    for (int i = 0; i < nq; ++i) q[i] += h * pqd[i];
    s.setTime(k == n ? t_next : t0 + static_cast<double>(k) * h);
    ++d.own_steps;
    if (!state_is_sane(m, s)) return false;
  }
  return true;
}

/* Total vertical contact force [N] at state s (realized to Velocity inside). */
double vertical_grf(const Model::Impl& m, const State& s) {
  m.system.realize(s, Stage::Velocity);
  double fy = 0;
  for (std::size_t k = 0; k < m.spheres.size(); ++k)
    fy += m.eval_sphere(s, static_cast<int>(k)).force[1];
  return fy;
}

}  // namespace

SimData::SimData(const Model& model) : impl_(std::make_unique<Impl>()) {
  impl_->model = &model;
  /* A private System per SimData (0.3 ms to build): Simbody 3.7's System is not safe to step from
     several threads at once, so this is what makes one Model shareable between threads. */
  impl_->sys = std::make_unique<Model::Impl>();
  build_system(*impl_->sys, model.spec(), model.options());
  impl_->integ = make_integrator(*impl_->sys);
  impl_->initialize(impl_->sys->default_state);
  fill_outputs(*impl_->sys, impl_->state(), outputs_);
}
SimData::~SimData() = default;
SimData::SimData(SimData&&) noexcept = default;
const Model& SimData::model() const { return *impl_->model; }
double SimData::time() const { return impl_->state().getTime(); }
long SimData::num_steps() const {
  return impl_->integ ? impl_->integ->getNumStepsTaken() : impl_->own_steps;
}
long SimData::num_evaluations() const {
  return impl_->integ ? impl_->integ->getNumRealizations() : impl_->own_evaluations;
}

SimStatus reset(SimData& data, const Pose& pose, const ResetOptions& options) {
  SimData::Impl& d = *data.impl_;
  const Model::Impl& m = *d.sys;
  const int n = static_cast<int>(m.muscles.size());
  State s = m.default_state;
  s.setTime(0);
  double* q = raw(s.updQ());
  double* u = raw(s.updU());
  for (int i = 0; i < kNumCoords; ++i) {
    const bool offset_ok = i != 1 && i != 2;  // SCONE: no offsets on *_tx, *_ty
    q[m.q_index[i]] = pose.q[i] + (offset_ok ? options.offsets[i] : 0.0);
    u[m.u_index[i]] = pose.u[i];
  }
  EXO_DEMAND(options.activations.empty() || static_cast<int>(options.activations.size()) == n,
             "reset: activations must be empty or one per muscle");
  /* Activations and held excitations equal, fibres in static equilibrium. */
  Vector& c = upd_controls(m, s);
  double* z = raw(s.updZ(m.idx.forces_subsystem)) + m.idx.z0;
  for (int i = 0; i < n; ++i) {
    const double a = muscle::clamp_activation(
        m.muscles[i].activation,
        options.activations.empty() ? options.equilibration_activation : options.activations[i]);
    z[i] = a;
    c[i] = a;
  }
  for (int e = 0; e < kNumExo; ++e) c[n + e] = 0;
  m.system.realize(s, Stage::Position);
  for (int i = 0; i < n; ++i) {
    const MuscleEval e = m.eval_muscle(s, i);
    const muscle::EquilibriumResult eq =
        muscle::compute_fiber_equilibrium(m.muscles[i].params, e.mtu_length, z[i]);
    z[n + i] = eq.fiber_length / m.muscles[i].params.optimal_fiber_length;
  }
  /* Pelvis height: vertical GRF = initial_load · BW, by bisection on pelvis_ty. */
  if (options.place_height && !m.spheres.empty()) {
    const SimTK::QIndex qy = m.q_index[2];
    m.system.realize(s, Stage::Position);
    double gap = 1e9;
    for (const auto& sp : m.spheres) {
      const Vec3 c0 = m.matter.getMobilizedBody(sp.center.body).getBodyTransform(s) * sp.center.p;
      gap = std::min(gap, c0[1] - sp.radius);
    }
    double hi = s.getQ()[qy] - gap;  // lowest sphere just touches: no force
    double lo = hi - 0.05;           // 5 cm penetration: far above any sane load
    const double target = options.initial_load * m.weight;
    auto force_at = [&](double y) {
      s.updQ()[qy] = y;
      return vertical_grf(m, s);
    };
    const double f_lo = target > 0 ? force_at(lo) : 0;
    double y =
        hi;  // no load wanted, or no load possible (spheres moving apart fast): just touching
    if (f_lo > target) {
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        (force_at(mid) > target ? lo : hi) = mid;
      }
      y = 0.5 * (lo + hi);
    } else if (f_lo > 0) {
      y = lo;  // the load is not reachable within 5 cm: as close as it gets
    }
    s.updQ()[qy] = y;
  }
  d.step_index = 0;
  data.status_ = SimStatus::kOk;
  if (!state_is_sane(m, s)) {
    data.status_ = SimStatus::kNumericalFailure;
    return data.status_;
  }
  d.initialize(s);
  fill_outputs(m, d.state(), data.outputs_);
  d.initial_com_height = data.outputs_.com_position[1];
  return data.status_;
}

SimStatus step(SimData& data, std::span<const double> excitations,
               std::span<const double> exo_command) {
  SimData::Impl& d = *data.impl_;
  const Model::Impl& m = *d.sys;
  const int n = static_cast<int>(m.muscles.size());
  EXO_DEMAND(static_cast<int>(excitations.size()) == n, "step: one excitation per muscle");
  EXO_DEMAND(static_cast<int>(exo_command.size()) == kNumExo, "step: kNumExo exo commands");
  if (data.status_ != SimStatus::kOk) return data.status_;
  for (double v : excitations)
    if (!std::isfinite(v)) return data.status_ = SimStatus::kNumericalFailure;
  for (double v : exo_command)
    if (!std::isfinite(v)) return data.status_ = SimStatus::kNumericalFailure;
  {
    Vector& c = upd_controls(m, d.upd_state());
    double* pc = raw(c);
    for (int i = 0; i < n; ++i) pc[i] = excitations[i];
    for (int e = 0; e < kNumExo; ++e) pc[n + e] = exo_command[e];
    d.reinitialize(Stage::Dynamics);
  }
  const double t_next = static_cast<double>(d.step_index + 1) * m.options.control_step;
  if (!d.integ) {
    if (!advance_fixed_step(d, t_next)) return data.status_ = SimStatus::kNumericalFailure;
  } else {
    SimTK::Integrator& in = *d.integ;
    try {
      while (in.getTime() < t_next) {
        const SimTK::Integrator::SuccessfulStepStatus st = in.stepTo(t_next, t_next);
        if (st == SimTK::Integrator::EndOfSimulation)
          return data.status_ = SimStatus::kIntegratorFailure;
        if (!state_is_sane(m, in.getState())) return data.status_ = SimStatus::kNumericalFailure;
      }
    } catch (const std::exception&) {
      return data.status_ = state_is_sane(m, in.getState()) ? SimStatus::kIntegratorFailure
                                                            : SimStatus::kNumericalFailure;
    }
  }
  ++d.step_index;
  fill_outputs(m, d.state(), data.outputs_);
  if (m.options.fall_com_fraction > 0 &&
      data.outputs_.com_position[1] < m.options.fall_com_fraction * d.initial_com_height)
    data.status_ = SimStatus::kFell;
  return data.status_;
}

MuscleGeometry muscle_geometry(const Model& model, const std::array<double, kNumCoords>& qv) {
  const Model::Impl& m = model.impl();
  std::lock_guard<std::mutex> lock(m.mutex);  // the Model's own System: one thread at a time
  State s = m.default_state;
  for (int i = 0; i < kNumCoords; ++i) s.updQ()[m.q_index[i]] = qv[i];
  m.system.realize(s, Stage::Position);
  MuscleGeometry g;
  SimTK::Vector_<SpatialVec> F(m.matter.getNumBodies());
  Vector f;
  Vec3 pts[kMaxPathPoints];
  Transform X[kMaxBodies];
  m.body_transforms(s, X);
  for (std::size_t i = 0; i < m.muscles.size(); ++i) {
    const MuscleData& md = m.muscles[i];
    m.path_points(X, static_cast<int>(i), pts);
    MuscleGeometry::Entry e;
    e.muscle = md.name;
    F.setToZero();
    /* Unit tension: generalized force = Jᵀ F = −dL/dq = the moment arm. */
    for (std::size_t k = 0; k + 1 < md.points.size(); ++k) {
      const Vec3 dv = pts[k + 1] - pts[k];
      e.mtu_length += dv.norm();
      const Vec3 fv = dv / dv.norm();
      const MobilizedBodyIndex b0 = md.points[k].body, b1 = md.points[k + 1].body;
      add_point_force(F, b0, m.matter.getMobilizedBody(b0).getBodyTransform(s).p(), pts[k], fv);
      add_point_force(F, b1, m.matter.getMobilizedBody(b1).getBodyTransform(s).p(), pts[k + 1],
                      -fv);
    }
    m.matter.multiplyBySystemJacobianTranspose(s, F, f);
    e.coordinates = md.crossed;
    for (int ci : md.crossed_index) e.moment_arms.push_back(f[m.u_index[ci]]);
    g.muscles.push_back(std::move(e));
  }
  return g;
}

double mechanical_energy(const SimData& data) {
  const Model::Impl& m = *data.impl().sys;
  const State& s = data.impl().state();
  m.system.realize(s, Stage::Dynamics);
  return m.system.calcEnergy(s);
}

std::array<double, 6> applied_force(const SimData& data, const std::string& body) {
  const Model::Impl& m = *data.impl().sys;
  auto it = m.body_index.find(body);
  if (it == m.body_index.end()) throw InputError("applied_force", "unknown body " + body);
  const State& s = data.impl().state();
  m.system.realize(s, Stage::Dynamics);
  const SpatialVec& f = m.system.getRigidBodyForces(s, Stage::Dynamics)[it->second];
  return {f[0][0], f[0][1], f[0][2], f[1][0], f[1][1], f[1][2]};
}

Linearization linearize(const SimData& data) {
  const Model::Impl& m = *data.impl().sys;
  const State& s = data.impl().state();
  m.system.realize(s, Stage::Acceleration);
  SimData::Impl::FrameJacobians frames;
  DenseMatrix D;
  damping_matrix(m, s, frames, D);
  SimTK::Matrix M;
  m.matter.calcM(s, M);
  Linearization l;
  const double* ud = raw(s.getUDot());
  for (int i = 0; i < kNumCoords; ++i) {
    l.accelerations[i] = ud[m.u_index[i]];
    for (int j = 0; j < kNumCoords; ++j) {
      l.mass_matrix[i * kNumCoords + j] = M(m.u_index[i], m.u_index[j]);
      l.damping[i * kNumCoords + j] = D(int(m.u_index[i]), int(m.u_index[j]));
    }
  }
  return l;
}

double evaluate_derivatives(SimData& data) {
  const Model::Impl& m = *data.impl().sys;
  State& s = data.impl().scratch;
  if (s.getNumSubsystems() == 0) s = data.impl().state();
  s.updQ();  // invalidates Stage::Position, as an integrator stage does
  m.system.realize(s, Stage::Acceleration);
  double sum = 0;
  const Vector& ud = s.getUDot();
  for (int i = 0; i < ud.size(); ++i) sum += ud[i];
  return sum;
}

void set_speeds(SimData& data, const std::array<double, kNumCoords>& u) {
  const Model::Impl& m = *data.impl().sys;
  State& s = data.impl().upd_state();
  for (int i = 0; i < kNumCoords; ++i) s.updU()[m.u_index[i]] = u[i];
  data.impl().reinitialize(Stage::Velocity);
}

}  // namespace exo::sim
