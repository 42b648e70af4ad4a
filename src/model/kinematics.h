// Planar forward kinematics of a ModelSpec without Simbody: body poses in ground from the 9
// coordinate values, and muscle path points in ground. Used for MTU-length / moment-arm checks and
// by tools that need geometry only (render, exo-sim --pose); the simulation itself uses Simbody's
// kinematics in src/sim.
#pragma once

#include <vector>

#include "model/model_spec.h"

namespace exo::model {

/// A body frame in ground: origin [m] and rotation angle about +z [rad] (all H0914 joints rotate
/// about z).
struct BodyPose {
  Vec3 origin{};     ///< body-frame origin in ground [m].
  double angle = 0;  ///< rotation about z of the body frame relative to ground [rad].
};

/// Poses of spec.bodies (same order) for coordinate values `q` (spec.coordinates order, [rad | m]).
/// Requires q.size() == spec.coordinates.size().
std::vector<BodyPose> compute_body_poses(const ModelSpec& spec, const std::vector<double>& q);

/// A point given in a body frame, expressed in ground [m].
Vec3 to_ground(const BodyPose& pose, const Vec3& point_in_body);

/// The path points of `muscle` in ground for the given body poses (indexed like spec.bodies) [m].
std::vector<Vec3> compute_path_in_ground(const ModelSpec& spec, const Muscle& muscle,
                                         const std::vector<BodyPose>& poses);

/// Straight-line MTU length of `muscle` at coordinates `q` [m].
double compute_mtu_length(const ModelSpec& spec, const Muscle& muscle,
                          const std::vector<double>& q);

/// Coordinate values for a named pose: the defaults with the listed coordinates overridden [rad |
/// m]. Requires every name to be a coordinate of spec.
std::vector<double> make_coordinates(const ModelSpec& spec, const std::vector<NamedValue>& values);

}  // namespace exo::model
