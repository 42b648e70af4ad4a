// build_system: the Simbody System of a model::ModelSpec and SimOptions, in parts: welded bodies
// merged into their parents, mass properties, mobilizers (Planar pelvis, Pins), the reported
// stations (torso, pelvis and foot COMs), muscles with their crossed coordinates, contact spheres,
// coordinate limits and exo motors, forces, and the State indices Simbody assigns.
#include <cmath>
#include <map>
#include <set>

#include "core/error.h"
#include "model/kinematics.h"
#include "sim/sim_impl.h"

namespace exo::sim {


namespace {

/* Where a spec body lives in the System: its Simbody body (the root it is welded to) and offset. */
struct Mapped {
  std::string root;
  Vec3 offset{0, 0,
              0};  // spec body frame origin in the root body's frame (all joint orientations are 0)
};

/* What the parts of build_system share while the System is built. */
struct Builder {
  Model::Impl& m;
  const model::ModelSpec& spec;
  const SimOptions& options;
  std::map<std::string, Mapped> mapped;                 // every spec body -> (root, offset)
  std::map<std::string, const model::Joint*> joint_of;  // every spec body -> its joint
  /* mass properties of each Simbody body about its origin (welded children included) */
  std::map<std::string, double> mass;
  std::map<std::string, Vec3> first_moment;
  std::map<std::string, SimTK::Inertia> inertia;
  std::map<std::string, MobilizedBody> mobod;
  std::map<std::string, std::pair<MobilizedBodyIndex, int>>
      coord_mob;  // coordinate -> (mobod, q within it)

  /* A point of a spec body as a Station of its Simbody body. */
  Station station(const std::string& body, const model::Vec3& p) {
    auto it = mapped.find(body);
    if (it == mapped.end() || it->second.root == "ground")
      throw InputError(spec.name, "unknown body " + body);
    return Station{mobod.at(it->second.root).getMobilizedBodyIndex(),
                   it->second.offset + to_simtk(p)};
  }
};

/* Merge welded bodies into their parents: every spec body maps to (Simbody body root, offset). */
void merge_welded_bodies(Builder& b) {
  const model::ModelSpec& spec = b.spec;
  b.mapped["ground"] = {"ground", Vec3(0)};
  for (const auto& body : spec.bodies) {
    const model::Joint* j = model::find_joint_of_child(spec, body.name);
    if (!j) throw InputError(spec.name, "body " + body.name + ": no joint has it as child");
    b.joint_of[body.name] = j;
    if (!b.mapped.count(j->parent))
      throw InputError(spec.name, "joint " + j->name + ": parent listed after child");
    if (j->type == model::JointType::kWeld) {
      const Mapped& pm = b.mapped[j->parent];
      if (pm.root == "ground")
        throw InputError(spec.name, "joint " + j->name + ": weld to ground not supported");
      b.mapped[body.name] = {
          pm.root, pm.offset + to_simtk(j->location_in_parent) - to_simtk(j->location_in_child)};
    } else {
      b.mapped[body.name] = {body.name, Vec3(0)};
    }
  }
}

/* Mass properties of each Simbody body about its origin (welded children included). */
void add_mass_properties(Builder& b) {
  for (const auto& body : b.spec.bodies) {
    const Mapped& mp = b.mapped[body.name];
    const Vec3 com = mp.offset + to_simtk(body.com);
    const SimTK::Inertia central(body.inertia[0], body.inertia[1], body.inertia[2]);
    /* SimTK's default-constructed Vec3/Inertia are NaN in Debian's (debug) build: start from
     * explicit zeros. */
    b.first_moment.try_emplace(mp.root, Vec3(0));
    b.inertia.try_emplace(mp.root, SimTK::Inertia(0));
    b.mass[mp.root] += body.mass;
    b.first_moment[mp.root] += body.mass * com;
    b.inertia[mp.root] += central.shiftFromMassCenter(com, body.mass);
  }
}

/* Mobilizers: a Planar or a Pin per non-welded body; every coordinate of the spec must be one. */
void add_mobilizers(Builder& b) {
  const model::ModelSpec& spec = b.spec;
  Model::Impl& m = b.m;
  b.mobod.emplace("ground", m.matter.Ground());
  for (const auto& body : spec.bodies) {
    const model::Joint* j = b.joint_of[body.name];
    if (j->type == model::JointType::kWeld) continue;
    const Mapped& pm = b.mapped[j->parent];
    MobilizedBody& parent = b.mobod.at(pm.root);
    const double mb = b.mass[body.name];
    const Vec3 com = mb > 0 ? b.first_moment[body.name] / mb : Vec3(0);
    const SimTK::MassProperties mp(mb, com, b.inertia[body.name]);
    const Transform X_PF(pm.offset + to_simtk(j->location_in_parent));
    const Transform X_BM(to_simtk(j->location_in_child));
    if (j->type == model::JointType::kPlanar) {
      if (j->coordinates.size() != 3)
        throw InputError(spec.name, "joint " + j->name + ": planar needs 3 coordinates");
      MobilizedBody::Planar pl(parent, X_PF, SimTK::Body::Rigid(mp), X_BM);
      b.mobod.emplace(body.name, pl);
    } else {
      if (j->coordinates.size() != 1)
        throw InputError(spec.name, "joint " + j->name + ": pin needs 1 coordinate");
      MobilizedBody::Pin pin(parent, X_PF, SimTK::Body::Rigid(mp), X_BM);
      b.mobod.emplace(body.name, pin);
    }
    for (std::size_t k = 0; k < j->coordinates.size(); ++k)
      b.coord_mob[j->coordinates[k]] = {b.mobod.at(body.name).getMobilizedBodyIndex(),
                                        static_cast<int>(k)};
    m.bodies.push_back(b.mobod.at(body.name).getMobilizedBodyIndex());
    if (int(m.bodies.back()) >= kMaxBodies)
      throw InputError(spec.name, "too many bodies for src/sim");
  }
  for (int i = 0; i < kNumCoords; ++i)
    if (!b.coord_mob.count(kCoordinateNames[i]))
      throw InputError(
          spec.name, std::string("coordinate ") + kCoordinateNames[i] + ": missing from the model");
  for (const auto& [name, mp] : b.mapped)
    if (mp.root != "ground") m.body_index[name] = b.mobod.at(mp.root).getMobilizedBodyIndex();
}

/* The reported stations: torso, pelvis and foot COMs; and the total mass. */
void add_stations(Builder& b) {
  const model::ModelSpec& spec = b.spec;
  Model::Impl& m = b.m;
  m.mass = model::total_mass(spec);
  /* The torso COM (trunk velocity); falls back to the pelvis COM if the model has no torso body. */
  if (const model::Body* t = model::find_body(spec, "torso"))
    m.torso_com = b.station("torso", t->com);
  else
    m.torso_com = b.station(spec.bodies.front().name, spec.bodies.front().com);

  if (const model::Body* pb = model::find_body(spec, "pelvis"))
    m.pelvis_com = b.station("pelvis", pb->com);
  else
    m.pelvis_com = b.station(spec.bodies.front().name, spec.bodies.front().com);
  for (int leg = 0; leg < 2; ++leg) {
    const model::Side side = leg == 0 ? model::Side::kRight : model::Side::kLeft;
    std::string foot;
    for (const auto& sp : spec.contact.spheres)
      if (sp.side == side) foot = sp.body;
    if (foot.empty())
      throw InputError(
          spec.name, std::string("no contact sphere on the ") + (leg ? "left" : "right") + " leg");
    m.foot_com[leg] = b.station(foot, model::find_body(spec, foot)->com);
  }
}

/* Muscles: parameters, path points as stations, and the coordinates each crosses. */
void add_muscles(Builder& b) {
  const model::ModelSpec& spec = b.spec;
  /* Tree structure for crossed coordinates: each Simbody body's parent body and its joint's
   * coordinates. */
  std::map<std::string, std::string> parent_root;
  std::map<std::string, std::vector<std::string>> coords_of_root;
  for (const auto& body : spec.bodies) {
    const model::Joint* j = b.joint_of[body.name];
    if (j->type == model::JointType::kWeld) continue;
    parent_root[body.name] = b.mapped[j->parent].root;
    coords_of_root[body.name] = j->coordinates;
  }
  auto ancestors = [&](std::string r) {
    std::vector<std::string> chain{r};
    while (r != "ground") chain.push_back(r = parent_root.at(r));
    return chain;
  };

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
      md.points.push_back(b.station(mu.path[k].body, mu.path[k].location));
      if (k == 0) continue;
      /* Joints on the tree path between consecutive points' bodies. */
      const auto pa = ancestors(b.mapped[mu.path[k - 1].body].root),
                 pb = ancestors(b.mapped[mu.path[k].body].root);
      const std::set<std::string> sa(pa.begin(), pa.end()), sb(pb.begin(), pb.end());
      for (const auto& x : pa)
        if (!sb.count(x)) crossed.insert(x);
      for (const auto& x : pb)
        if (!sa.count(x)) crossed.insert(x);
    }
    for (int i = 0; i < kNumCoords; ++i)
      for (const auto& r : crossed)
        for (const auto& c : coords_of_root[r])
          if (c == kCoordinateNames[i]) {
            md.crossed.push_back(c);
            md.crossed_index.push_back(i);
          }
    b.m.muscles.push_back(std::move(md));
  }
}

/* Contact: the material, and the spheres when options.contact. */
void add_contact(Builder& b) {
  const model::ModelSpec& spec = b.spec;
  Model::Impl& m = b.m;
  const auto& mat = spec.contact.material;
  m.contact.stiffness = mat.stiffness;
  m.contact.dissipation = mat.dissipation;
  m.contact.static_friction = mat.static_friction;
  m.contact.dynamic_friction = mat.dynamic_friction;
  m.contact.viscous_friction = mat.viscous_friction;
  m.contact.transition_velocity = mat.transition_velocity;
  if (b.options.contact) {
    for (const auto& sp : spec.contact.spheres) {
      SphereData sd{b.station(sp.body, sp.location), sp.radius,
                    sp.side == model::Side::kLeft ? 1 : 0};
      if (sp.side == model::Side::kNone)
        throw InputError(spec.name, "contact sphere " + sp.name + ": no side");
      m.spheres.push_back(sd);
    }
  }
}

/* Coordinate limits (the knee limits and the optional hip/ankle limits as the options say) and the
   coordinates of the exo motors. */
void add_limits_and_exo(Builder& b) {
  const model::ModelSpec& spec = b.spec;
  Model::Impl& m = b.m;
  for (const auto& l : spec.limits) {
    const bool knee = l.coordinate.rfind("knee", 0) == 0;
    const bool on =
        l.enabled_by_default ? b.options.knee_limits : (b.options.hip_ankle_limits && !knee);
    if (!on) continue;
    LimitData ld{l, coordinate_slot(l.coordinate), -1};
    if (ld.coord < 0)
      throw InputError(spec.name, "limit " + l.name + ": unknown coordinate " + l.coordinate);
    for (int s = 0; s < 6; ++s)
      if (l.coordinate == kLimitCoordinateNames[s]) ld.out_slot = s;
    m.limits.push_back(ld);
  }
  for (int e = 0; e < kNumExo; ++e) m.exo_coord[e] = coordinate_slot(kExoCoordinateNames[e]);
}

/* Forces: gravity, then the custom forces (forces.cpp); and the body weight. */
void add_forces(Builder& b) {
  Model::Impl& m = b.m;
  const model::Vec3& g = b.spec.gravity;
  const Vec3 gv = b.options.gravity_scale * to_simtk(g);
  SimTK::Force::UniformGravity(m.forces, m.matter, gv);
  add_custom_forces(m);
  m.weight = m.mass * std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]) *
             std::abs(b.options.gravity_scale);
}

/* Realizes the topology: the default state, and each coordinate's q and u index in it. */
void realize_topology(Builder& b) {
  Model::Impl& m = b.m;
  m.system.realizeTopology();
  m.default_state = m.system.getDefaultState();
  for (int i = 0; i < kNumCoords; ++i) {
    const auto& [mbi, k] = b.coord_mob[kCoordinateNames[i]];
    const MobilizedBody& mb = m.matter.getMobilizedBody(mbi);
    m.q_index[i] = SimTK::QIndex(mb.getFirstQIndex(m.default_state) + k);
    m.u_index[i] = SimTK::UIndex(mb.getFirstUIndex(m.default_state) + k);
  }
}

}  // namespace

void build_system(Model::Impl& m, const model::ModelSpec& spec, const SimOptions& options) {
  if (auto err = options.validate()) throw InputError("sim options", *err);
  if (auto err = model::validate(spec))
    throw InputError(spec.name.empty() ? "model" : spec.name, *err);
  m.spec = spec;
  m.options = options;
  Builder b{m, spec, options, {}, {}, {}, {}, {}, {}, {}};
  merge_welded_bodies(b);
  add_mass_properties(b);
  add_mobilizers(b);
  add_stations(b);
  add_muscles(b);
  add_contact(b);
  add_limits_and_exo(b);
  add_forces(b);
  realize_topology(b);
}

}  // namespace exo::sim
