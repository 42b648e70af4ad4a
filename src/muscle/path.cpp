#include "muscle/path.h"

#include <cmath>

#include "core/error.h"

namespace exo::muscle {

PathGeometry compute_path_geometry(const std::vector<Vec3>& points) {
  EXO_DEMAND(points.size() >= 2, "a path needs at least 2 points");
  PathGeometry g;
  g.directions.reserve(points.size() - 1);
  for (std::size_t i = 1; i < points.size(); ++i) {
    const Vec3 d{points[i][0] - points[i - 1][0], points[i][1] - points[i - 1][1],
                 points[i][2] - points[i - 1][2]};
    const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    EXO_DEMAND(len > 0, "consecutive path points coincide");
    g.length += len;
    g.directions.push_back({d[0] / len, d[1] / len, d[2] / len});
  }
  return g;
}

double compute_path_lengthening_speed(const PathGeometry& geometry,
                                      const std::vector<Vec3>& point_velocities) {
  EXO_DEMAND(point_velocities.size() == geometry.directions.size() + 1,
             "one velocity per path point");
  double speed = 0;
  for (std::size_t i = 0; i < geometry.directions.size(); ++i) {
    const Vec3& d = geometry.directions[i];
    const Vec3& a = point_velocities[i];
    const Vec3& b = point_velocities[i + 1];
    speed += d[0] * (b[0] - a[0]) + d[1] * (b[1] - a[1]) + d[2] * (b[2] - a[2]);
  }
  return speed;
}

}  // namespace exo::muscle
