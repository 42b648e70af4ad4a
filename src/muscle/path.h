// Straight-line muscle path geometry given the path points already expressed in ground (no
// Simbody): the MTU length and the unit direction of each segment (the tendon force pulls each
// point along them).
#pragma once

#include <array>
#include <vector>

namespace exo::muscle {

/// A 3-vector in ground [m].
using Vec3 = std::array<double, 3>;

/// Length and segment directions of a point path.
struct PathGeometry {
  double length = 0;             ///< Σ |p[i+1] − p[i]| [m].
  std::vector<Vec3> directions;  ///< unit (p[i+1] − p[i]) / |…| for each of the n−1 segments [-].
};

/// Geometry of the polyline through `points` (≥ 2 points, consecutive points distinct).
PathGeometry compute_path_geometry(const std::vector<Vec3>& points);

/// Rate of change of the path length [m/s] given each point's velocity in ground: Σ d_i · (v[i+1] −
/// v[i]).
double compute_path_lengthening_speed(const PathGeometry& geometry,
                                      const std::vector<Vec3>& point_velocities);

}  // namespace exo::muscle
