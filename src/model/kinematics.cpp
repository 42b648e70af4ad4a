#include "model/kinematics.h"

#include <cmath>

namespace exo::model {
namespace {

Vec3 rotate_z(double angle, const Vec3& v) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]};
}

}  // namespace

Vec3 to_ground(const BodyPose& pose, const Vec3& point_in_body) {
  Vec3 r = rotate_z(pose.angle, point_in_body);
  return {pose.origin[0] + r[0], pose.origin[1] + r[1], pose.origin[2] + r[2]};
}

std::vector<BodyPose> compute_body_poses(const ModelSpec& spec, const std::vector<double>& q) {
  EXO_DEMAND(q.size() == spec.coordinates.size(), "one value per coordinate");
  std::vector<BodyPose> poses(spec.bodies.size());
  auto value = [&](const std::string& name) {
    int i = find_coordinate_index(spec, name);
    EXO_DEMAND(i >= 0, "coordinate " + name);
    return q[static_cast<std::size_t>(i)];
  };
  /* Bodies are listed parents first (validate() checks this), so one pass suffices. */
  for (std::size_t b = 0; b < spec.bodies.size(); ++b) {
    const Joint* j = find_joint_of_child(spec, spec.bodies[b].name);
    EXO_DEMAND(j != nullptr, "joint of " + spec.bodies[b].name);
    BodyPose parent;
    if (j->parent != "ground") {
      for (std::size_t p = 0; p < b; ++p) {
        if (spec.bodies[p].name == j->parent) parent = poses[p];
      }
    }
    /* Joint frame in ground (joint frames have zero orientation in both bodies in H0914). */
    Vec3 joint = to_ground(parent, j->location_in_parent);
    double angle = parent.angle;
    switch (j->type) {
      case JointType::kPlanar: {
        /* Child origin translated by (tx, ty) in the parent's joint frame, then rotated by tilt. */
        Vec3 t = rotate_z(parent.angle, {value(j->coordinates[1]), value(j->coordinates[2]), 0});
        joint = {joint[0] + t[0], joint[1] + t[1], joint[2] + t[2]};
        angle += value(j->coordinates[0]);
        break;
      }
      case JointType::kPin:
        angle += value(j->coordinates[0]);
        break;
      case JointType::kWeld:
        break;
    }
    Vec3 off = rotate_z(angle, j->location_in_child);
    poses[b].angle = angle;
    poses[b].origin = {joint[0] - off[0], joint[1] - off[1], joint[2] - off[2]};
  }
  return poses;
}

std::vector<Vec3> compute_path_in_ground(const ModelSpec& spec, const Muscle& muscle,
                                         const std::vector<BodyPose>& poses) {
  EXO_DEMAND(poses.size() == spec.bodies.size(), "one pose per body");
  std::vector<Vec3> out;
  out.reserve(muscle.path.size());
  for (const PathPoint& p : muscle.path) {
    std::size_t b = 0;
    while (b < spec.bodies.size() && spec.bodies[b].name != p.body) ++b;
    EXO_DEMAND(b < spec.bodies.size(), "path body " + p.body);
    out.push_back(to_ground(poses[b], p.location));
  }
  return out;
}

double compute_mtu_length(const ModelSpec& spec, const Muscle& muscle,
                          const std::vector<double>& q) {
  std::vector<Vec3> pts = compute_path_in_ground(spec, muscle, compute_body_poses(spec, q));
  double length = 0;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    double dx = pts[i][0] - pts[i - 1][0], dy = pts[i][1] - pts[i - 1][1],
           dz = pts[i][2] - pts[i - 1][2];
    length += std::sqrt(dx * dx + dy * dy + dz * dz);
  }
  return length;
}

std::vector<double> make_coordinates(const ModelSpec& spec, const std::vector<NamedValue>& values) {
  std::vector<double> q;
  q.reserve(spec.coordinates.size());
  for (const Coordinate& c : spec.coordinates) q.push_back(c.default_value);
  for (const NamedValue& v : values) {
    int i = find_coordinate_index(spec, v.name);
    EXO_DEMAND(i >= 0, "unknown coordinate " + v.name);
    q[static_cast<std::size_t>(i)] = v.value;
  }
  return q;
}

}  // namespace exo::model
