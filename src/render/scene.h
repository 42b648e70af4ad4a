// The CPU side of a frame: a side camera (own lookAt/perspective, column-major like OpenGL), the
// projection of ground points to pixels, and the triangle/line mesh of one model pose built from
// the ModelSpec's geometry and planar kinematics (model/kinematics.h). No OpenGL here: the renderer
// draws these arrays as they are.
//
// Drawing conventions (the model has no visual geometry; these are illustrative and documented
// here):
// - femur and tibia: capsules from the body's joint centre to its child's joint centre (radius
// kFemurRadius,
//   kTibiaRadius); the foot (calcn): capsules ankle->heel sphere, ankle->toe sphere, heel->toe,
//   plus its contact spheres at their model radius in a darker colour;
// - pelvis: a box around the hip and back joint centres (padded by kPelvisPadding);
// - torso: a capsule from the back joint along the torso's COM direction to 1.6 x |COM|
// ("shoulders"), and a
//   head sphere (radius kHeadRadius) above it; H0914 has no head body, its mass is in the torso;
// - muscles: tubes (radius kMuscleRadius) through their path points, coloured by
// activation_colour(a);
// - left-side bodies are drawn darker than right-side ones (the camera looks at the right side);
// - ground: the plane y = 0 with grid lines every kGridSpacing.
#pragma once

#include <array>
#include <vector>

#include "model/model_spec.h"
#include "render/image.h"

namespace exo::render {

/// Capsule radii and sizes of the drawing conventions above [m].
inline constexpr double kFemurRadius = 0.030;
inline constexpr double kTibiaRadius = 0.024;
inline constexpr double kFootRadius = 0.016;
inline constexpr double kMuscleRadius = 0.007;
inline constexpr double kTrunkRadius = 0.085;
inline constexpr double kHeadRadius = 0.10;
inline constexpr double kPelvisPadding = 0.03;
inline constexpr double kGridSpacing = 0.25;

/// A perspective camera: eye, look-at target and up vector in ground [m], vertical field of view
/// [rad].
struct Camera {
  model::Vec3 eye{0, 1.0, 4.0};
  model::Vec3 target{0, 0.9, 0};
  model::Vec3 up{0, 1, 0};
  double fov_y = 0.5235987755982988;  ///< [rad] (30 deg)
  double z_near = 0.1;                ///< [m]
  double z_far = 50;                  ///< [m]
};

/// A camera on the model's right side (+z, looking along -z, x forward = right on screen) aimed at
/// `target`, at the distance where a view_width x view_height [m] window around the target fits an
/// image of aspect width/height; the eye is raised by `elevation` [m] over the target so the ground
/// grid shows.
Camera make_side_camera(const model::Vec3& target, double view_width, double view_height,
                        double aspect, double elevation = 0.25);

/// A 4x4 matrix, column-major (OpenGL order: element (row r, column c) at [4 * c + r]).
using Mat4 = std::array<double, 16>;

/// gluLookAt's view matrix.
Mat4 make_view_matrix(const Camera& camera);
/// gluPerspective's projection matrix for aspect = width / height.
Mat4 make_projection_matrix(const Camera& camera, double aspect);

/// Where a ground point lands in a width x height image: {x, y, depth} with x to the right and y
/// down in pixels (pixel (i, j) covers [i, i+1) x [j, j+1)), depth the window depth in [0, 1]
/// (outside means clipped).
model::Vec3 project(const Camera& camera, int width, int height, const model::Vec3& point);

/// One pose to draw: coordinate values (spec.coordinates order) and muscle activations
/// (spec.muscles order, or empty for all 0).
struct Pose {
  std::vector<double> q;           ///< [rad | m]
  std::vector<double> activation;  ///< [-] in [0, 1]
};

/// What a frame contains.
struct SceneOptions {
  bool ground = true;   ///< the ground plane and grid.
  bool muscles = true;  ///< muscle tubes.
  bool bones = true;    ///< segments, contact spheres, trunk, head.
  Rgb ground_colour{0.86f, 0.86f, 0.84f};
  Rgb grid_colour{0.55f, 0.55f, 0.55f};
  Rgb bone_colour{0.88f, 0.84f, 0.74f};    ///< right side, pelvis, torso, head.
  float left_shade = 0.62f;                ///< left-side colour factor.
  Rgb sphere_colour{0.30f, 0.32f, 0.38f};  ///< contact spheres.
  double ground_half_extent = 4;  ///< ground drawn over target.x ± this [m] (and z ± this / 2).
  int tessellation = 16;          ///< segments around a capsule or sphere (>= 6).
};

/// Lit triangles and unlit lines in ground coordinates, ready for glDrawArrays (3 floats per
/// vertex).
struct Mesh {
  std::vector<float> positions;       ///< triangles: 3 vertices per triangle, x y z each [m].
  std::vector<float> normals;         ///< one unit normal per triangle vertex.
  std::vector<float> colours;         ///< one RGB colour per triangle vertex.
  std::vector<float> line_positions;  ///< line segments: 2 vertices each [m].
  std::vector<float> line_colours;    ///< one RGB colour per line vertex.
  std::size_t triangle_count() const { return positions.size() / 9; }
};

/// The mesh of `pose` of `spec`; the ground is centred on `ground_centre_x` [m]. Requires
/// pose.q.size() == spec.coordinates.size() and pose.activation empty or of size
/// spec.muscles.size().
Mesh make_pose_mesh(const model::ModelSpec& spec, const Pose& pose, const SceneOptions& options,
                    double ground_centre_x);

/// The pelvis origin in ground for coordinates q [m] (where a following camera looks).
model::Vec3 find_pelvis_origin(const model::ModelSpec& spec, const std::vector<double>& q);

}  // namespace exo::render
