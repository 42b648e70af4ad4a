#include "render/scene.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "model/kinematics.h"

namespace exo::render {
namespace {

using model::Vec3;

constexpr double kPi = 3.14159265358979323846;
constexpr double kGridLift = 0.0015;  ///< grid lines drawn this far above the ground plane [m].

Vec3 add(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 scale(const Vec3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3 normalized(const Vec3& a) {
  const double n = std::sqrt(dot(a, a));
  return n > 0 ? scale(a, 1 / n) : Vec3{0, 1, 0};
}
Vec3 rotate_z(double angle, const Vec3& v) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]};
}
Rgb shade(const Rgb& c, float f) { return {c.r * f, c.g * f, c.b * f}; }

bool ends_with(const std::string& s, const char* suffix) {
  const std::string t(suffix);
  return s.size() >= t.size() && s.compare(s.size() - t.size(), t.size(), t) == 0;
}

/* Appends triangles and lines to a Mesh. */
class MeshBuilder {
 public:
  explicit MeshBuilder(Mesh& mesh) : m_(mesh) {}

  void vertex(const Vec3& p, const Vec3& n, const Rgb& c) {
    for (int i = 0; i < 3; ++i) m_.positions.push_back(static_cast<float>(p[i]));
    for (int i = 0; i < 3; ++i) m_.normals.push_back(static_cast<float>(n[i]));
    m_.colours.insert(m_.colours.end(), {c.r, c.g, c.b});
  }
  void line(const Vec3& a, const Vec3& b, const Rgb& c) {
    for (const Vec3* p : {&a, &b}) {
      for (int i = 0; i < 3; ++i) m_.line_positions.push_back(static_cast<float>((*p)[i]));
      m_.line_colours.insert(m_.line_colours.end(), {c.r, c.g, c.b});
    }
  }
  void quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, const Vec3& n,
            const Rgb& col) {
    vertex(a, n, col), vertex(b, n, col), vertex(c, n, col);
    vertex(a, n, col), vertex(c, n, col), vertex(d, n, col);
  }

  /* A UV sphere with `n` segments around and n / 2 rings (unit directions computed once per call).
   */
  void sphere(const Vec3& centre, double r, const Rgb& col, int n) {
    const int rings = std::max(3, n / 2);
    std::vector<Vec3> dir(static_cast<std::size_t>((n + 1) * (rings + 1)));
    for (int j = 0; j <= rings; ++j) {
      const double theta = kPi * j / rings;
      for (int i = 0; i <= n; ++i) {
        const double phi = 2 * kPi * i / n;
        dir[static_cast<std::size_t>(j * (n + 1) + i)] = {
            std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)};
      }
    }
    auto d = [&](int i, int j) -> const Vec3& {
      return dir[static_cast<std::size_t>(j * (n + 1) + i)];
    };
    auto p = [&](const Vec3& u) { return add(centre, scale(u, r)); };
    for (int j = 0; j < rings; ++j) {
      for (int i = 0; i < n; ++i) {
        const Vec3 &n00 = d(i, j), &n10 = d(i + 1, j), &n01 = d(i, j + 1), &n11 = d(i + 1, j + 1);
        vertex(p(n00), n00, col), vertex(p(n01), n01, col), vertex(p(n11), n11, col);
        vertex(p(n00), n00, col), vertex(p(n11), n11, col), vertex(p(n10), n10, col);
      }
    }
  }

  /* An open cylinder of radius r from a to b. */
  void cylinder(const Vec3& a, const Vec3& b, double r, const Rgb& col, int n) {
    const Vec3 d = normalized(sub(b, a));
    const Vec3 helper = std::abs(d[2]) < 0.9 ? Vec3{0, 0, 1} : Vec3{1, 0, 0};
    const Vec3 u = normalized(cross(d, helper)), v = cross(d, u);
    for (int i = 0; i < n; ++i) {
      const double p0 = 2 * kPi * i / n, p1 = 2 * kPi * (i + 1) / n;
      const Vec3 n0 = add(scale(u, std::cos(p0)), scale(v, std::sin(p0)));
      const Vec3 n1 = add(scale(u, std::cos(p1)), scale(v, std::sin(p1)));
      const Vec3 a0 = add(a, scale(n0, r)), a1 = add(a, scale(n1, r));
      const Vec3 b0 = add(b, scale(n0, r)), b1 = add(b, scale(n1, r));
      vertex(a0, n0, col), vertex(b0, n0, col), vertex(b1, n1, col);
      vertex(a0, n0, col), vertex(b1, n1, col), vertex(a1, n1, col);
    }
  }

  void capsule(const Vec3& a, const Vec3& b, double r, const Rgb& col, int n) {
    cylinder(a, b, r, col, n);
    sphere(a, r, col, n);
    sphere(b, r, col, n);
  }

  /* A box [lo, hi] given in a body frame, placed by the body pose. */
  void box(const model::BodyPose& pose, const Vec3& lo, const Vec3& hi, const Rgb& col) {
    auto c = [&](int ix, int iy, int iz) {
      return model::to_ground(pose, {ix ? hi[0] : lo[0], iy ? hi[1] : lo[1], iz ? hi[2] : lo[2]});
    };
    auto nrm = [&](const Vec3& v) { return rotate_z(pose.angle, v); };
    quad(c(1, 0, 0), c(1, 1, 0), c(1, 1, 1), c(1, 0, 1), nrm({1, 0, 0}), col);
    quad(c(0, 0, 0), c(0, 0, 1), c(0, 1, 1), c(0, 1, 0), nrm({-1, 0, 0}), col);
    quad(c(0, 1, 0), c(0, 1, 1), c(1, 1, 1), c(1, 1, 0), nrm({0, 1, 0}), col);
    quad(c(0, 0, 0), c(1, 0, 0), c(1, 0, 1), c(0, 0, 1), nrm({0, -1, 0}), col);
    quad(c(0, 0, 1), c(1, 0, 1), c(1, 1, 1), c(0, 1, 1), nrm({0, 0, 1}), col);
    quad(c(0, 0, 0), c(0, 1, 0), c(1, 1, 0), c(1, 0, 0), nrm({0, 0, -1}), col);
  }

 private:
  Mesh& m_;
};

void add_ground(MeshBuilder& mb, const SceneOptions& o, double centre_x) {
  const double ex = o.ground_half_extent, ez = o.ground_half_extent / 2;
  const double x0 = centre_x - ex, x1 = centre_x + ex;
  mb.quad({x0, 0, -ez}, {x0, 0, ez}, {x1, 0, ez}, {x1, 0, -ez}, {0, 1, 0}, o.ground_colour);
  /* Grid lines at multiples of kGridSpacing in ground, so they move past a following camera. */
  for (double x = std::ceil(x0 / kGridSpacing) * kGridSpacing; x <= x1; x += kGridSpacing) {
    mb.line({x, kGridLift, -ez}, {x, kGridLift, ez}, o.grid_colour);
  }
  for (double z = std::ceil(-ez / kGridSpacing) * kGridSpacing; z <= ez; z += kGridSpacing) {
    mb.line({x0, kGridLift, z}, {x1, kGridLift, z}, o.grid_colour);
  }
}

void add_bodies(MeshBuilder& mb, const model::ModelSpec& spec,
                const std::vector<model::BodyPose>& poses, const SceneOptions& o) {
  const int n = std::max(6, o.tessellation);
  for (std::size_t b = 0; b < spec.bodies.size(); ++b) {
    const model::Body& body = spec.bodies[b];
    const model::BodyPose& pose = poses[b];
    const Rgb col = ends_with(body.name, "_l") ? shade(o.bone_colour, o.left_shade) : o.bone_colour;
    const model::Joint* own = model::find_joint_of_child(spec, body.name);
    EXO_DEMAND(own != nullptr, "every body has a joint");
    const Vec3 proximal = own->location_in_child;
    std::vector<Vec3> child_centres;
    for (const model::Joint& j : spec.joints) {
      if (j.parent == body.name) child_centres.push_back(j.location_in_parent);
    }
    std::vector<Vec3> spheres;
    std::vector<double> radii;
    for (const model::ContactSphere& s : spec.contact.spheres) {
      if (s.body == body.name) spheres.push_back(s.location), radii.push_back(s.radius);
    }
    auto g = [&](const Vec3& p) { return model::to_ground(pose, p); };

    if (body.name == "pelvis") {
      /* A box around the own origin and the child joint centres, padded in x and y. */
      Vec3 lo = proximal, hi = proximal;
      for (const Vec3& c : child_centres) {
        for (int i = 0; i < 3; ++i) lo[i] = std::min(lo[i], c[i]), hi[i] = std::max(hi[i], c[i]);
      }
      for (int i = 0; i < 2; ++i) lo[i] -= kPelvisPadding, hi[i] += kPelvisPadding;
      mb.box(pose, lo, hi, col);
    } else if (body.name == "torso") {
      const Vec3 axis = normalized(body.com);
      const double len = 1.6 * std::sqrt(dot(body.com, body.com));
      const Vec3 shoulder = add(proximal, scale(axis, len));
      mb.capsule(g(proximal), g(shoulder), kTrunkRadius, col, n);
      mb.sphere(g(add(shoulder, scale(axis, kTrunkRadius * 0.5 + kHeadRadius))), kHeadRadius, col,
                n);
    } else if (!spheres.empty()) {
      /* A foot: a triangle of thin capsules ankle-heel-toe, spheres at their model radius. */
      std::size_t heel = 0, toe = 0;
      for (std::size_t i = 0; i < spheres.size(); ++i) {
        if (spheres[i][0] < spheres[heel][0]) heel = i;
        if (spheres[i][0] > spheres[toe][0]) toe = i;
      }
      mb.capsule(g(proximal), g(spheres[heel]), kFootRadius, col, n);
      mb.capsule(g(proximal), g(spheres[toe]), kFootRadius, col, n);
      mb.capsule(g(spheres[heel]), g(spheres[toe]), kFootRadius, col, n);
      const Rgb sc =
          ends_with(body.name, "_l") ? shade(o.sphere_colour, o.left_shade) : o.sphere_colour;
      for (std::size_t i = 0; i < spheres.size(); ++i) mb.sphere(g(spheres[i]), radii[i], sc, n);
    } else {
      const double r = body.name.rfind("femur", 0) == 0 ? kFemurRadius : kTibiaRadius;
      for (const Vec3& c : child_centres) mb.capsule(g(proximal), g(c), r, col, n);
    }
  }
}

void add_muscles(MeshBuilder& mb, const model::ModelSpec& spec,
                 const std::vector<model::BodyPose>& poses, const Pose& pose,
                 const SceneOptions& o) {
  const int n = std::max(6, o.tessellation / 2);
  for (std::size_t m = 0; m < spec.muscles.size(); ++m) {
    const double a = pose.activation.empty() ? 0.0 : pose.activation[m];
    const Rgb col = activation_colour(a);
    const std::vector<Vec3> path = model::compute_path_in_ground(spec, spec.muscles[m], poses);
    for (std::size_t i = 0; i < path.size(); ++i) {
      mb.sphere(path[i], kMuscleRadius, col, n);
      if (i > 0) mb.cylinder(path[i - 1], path[i], kMuscleRadius, col, n);
    }
  }
}

}  // namespace

Camera make_side_camera(const Vec3& target, double view_width, double view_height, double aspect,
                        double elevation) {
  EXO_DEMAND(view_width > 0 && view_height > 0 && aspect > 0, "positive view size and aspect");
  Camera c;
  c.target = target;
  const double t = std::tan(c.fov_y / 2);
  const double d = std::max(view_height / 2 / t, view_width / 2 / (t * aspect));
  c.eye = {target[0], target[1] + elevation, target[2] + d};
  c.z_near = std::max(0.05, d / 20);
  c.z_far = d * 4 + 10;
  return c;
}

Mat4 make_view_matrix(const Camera& c) {
  const Vec3 f = normalized(sub(c.target, c.eye));
  const Vec3 s = normalized(cross(f, c.up));
  const Vec3 u = cross(s, f);
  Mat4 m{};
  for (int i = 0; i < 3; ++i) {
    m[4 * i + 0] = s[i];
    m[4 * i + 1] = u[i];
    m[4 * i + 2] = -f[i];
  }
  m[12] = -dot(s, c.eye);
  m[13] = -dot(u, c.eye);
  m[14] = dot(f, c.eye);
  m[15] = 1;
  return m;
}

Mat4 make_projection_matrix(const Camera& c, double aspect) {
  const double f = 1 / std::tan(c.fov_y / 2);
  Mat4 m{};
  m[0] = f / aspect;
  m[5] = f;
  m[10] = (c.z_far + c.z_near) / (c.z_near - c.z_far);
  m[11] = -1;
  m[14] = 2 * c.z_far * c.z_near / (c.z_near - c.z_far);
  return m;
}

Vec3 project(const Camera& camera, int width, int height, const Vec3& p) {
  const Mat4 v = make_view_matrix(camera);
  const Mat4 pr = make_projection_matrix(camera, static_cast<double>(width) / height);
  double eye[4], clip[4];
  for (int r = 0; r < 4; ++r) eye[r] = v[r] * p[0] + v[4 + r] * p[1] + v[8 + r] * p[2] + v[12 + r];
  for (int r = 0; r < 4; ++r) {
    clip[r] = pr[r] * eye[0] + pr[4 + r] * eye[1] + pr[8 + r] * eye[2] + pr[12 + r] * eye[3];
  }
  const double nx = clip[0] / clip[3], ny = clip[1] / clip[3], nz = clip[2] / clip[3];
  return {(nx + 1) / 2 * width, (1 - ny) / 2 * height, (nz + 1) / 2};
}

Vec3 find_pelvis_origin(const model::ModelSpec& spec, const std::vector<double>& q) {
  const std::vector<model::BodyPose> poses = model::compute_body_poses(spec, q);
  for (std::size_t b = 0; b < spec.bodies.size(); ++b) {
    if (spec.bodies[b].name == "pelvis") return poses[b].origin;
  }
  EXO_DEMAND(!poses.empty(), "a model with bodies");
  return poses[0].origin;
}

Mesh make_pose_mesh(const model::ModelSpec& spec, const Pose& pose, const SceneOptions& options,
                    double ground_centre_x) {
  EXO_DEMAND(pose.q.size() == spec.coordinates.size(), "one value per coordinate");
  EXO_DEMAND(pose.activation.empty() || pose.activation.size() == spec.muscles.size(),
             "one activation per muscle (or none)");
  Mesh mesh;
  MeshBuilder mb(mesh);
  const std::vector<model::BodyPose> poses = model::compute_body_poses(spec, pose.q);
  if (options.ground) add_ground(mb, options, ground_centre_x);
  if (options.bones) add_bodies(mb, spec, poses, options);
  if (options.muscles) add_muscles(mb, spec, poses, pose, options);
  return mesh;
}

}  // namespace exo::render
