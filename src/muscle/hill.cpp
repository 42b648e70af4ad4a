#include "muscle/hill.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "muscle/curves.h"

namespace exo::muscle {
namespace {

/* fV curve constants shared with curves.cpp (Hyfydy m2012fast). */
constexpr double kFvC = 0.227;
constexpr double kFvE = 0.110;
constexpr double kFvMax = 1.6;

/* sin(kMaxPennationAngle) = sqrt(1 − 0.1²). */
constexpr double kSinMaxPennation = 0.99498743710662;

/* Fibre thickness and the shortest fibre, computed once per call (one sin). */
struct Shape {
  double h;
  double l_min;
};

Shape shape(const MuscleParams& p) {
  const double h = p.optimal_fiber_length * std::sin(p.pennation_angle);
  return {h, std::max(h / kSinMaxPennation, 0.01 * p.optimal_fiber_length)};
}

/* Tendon length and cos α for a fibre length (constant-thickness pennation). */
struct Geometry {
  double fiber_length;
  double cos_alpha;
  double tendon_length;
};

Geometry geometry(const Shape& sh, double mtu_length, double fiber_length) {
  const double lf = std::max(fiber_length, sh.l_min);
  const double s = sh.h / lf;
  const double c = std::sqrt(1 - s * s);
  return {lf, c, mtu_length - lf * c};
}

/* Residual of the static equilibrium (v = 0) [F_max] and its derivative with respect to l_f
 * [F_max/m]. */
struct Residual {
  double value;
  double derivative;
  double tendon_force;  // [F_max]
};

Residual static_residual(const MuscleParams& p, const Shape& sh, double mtu_length,
                         double activation, double fiber_length) {
  const Geometry g = geometry(sh, mtu_length, fiber_length);
  const double strain = (g.tendon_length - p.tendon_slack_length) / p.tendon_slack_length;
  const double ft = tendon_force_strain(strain);
  const double l = g.fiber_length / p.optimal_fiber_length;
  const double fm = activation * active_force_length(l) + passive_force_length(l);
  const double dfm =
      (activation * active_force_length_derivative(l) + passive_force_length_derivative(l)) /
      p.optimal_fiber_length;
  const double h = sh.h;
  const double dcos = h * h / (g.fiber_length * g.fiber_length * g.fiber_length) / g.cos_alpha;
  /* d l_t / d l_f = −1 / cos α. */
  const double dft =
      -tendon_force_strain_derivative(strain) / (g.cos_alpha * p.tendon_slack_length);
  return {ft - fm * g.cos_alpha, dft - (dfm * g.cos_alpha + fm * dcos), ft};
}

}  // namespace

double fiber_thickness(const MuscleParams& p) { return shape(p).h; }

double min_fiber_length(const MuscleParams& p) { return shape(p).l_min; }

double cos_pennation(const MuscleParams& p, double fiber_length) {
  return geometry(shape(p), 0, fiber_length).cos_alpha;
}

double solve_normalized_fiber_velocity(double a_fl, double beta, double y) {
  EXO_DEMAND(beta > 0 && a_fl >= 0, "fibre-velocity solve needs β > 0 and a·fL ≥ 0");
  if (y >= a_fl) {
    /* Eccentric branch v ≥ 0: β v² + (1.6 A + E β − y) v + E (A − y) = 0, the non-negative root. */
    const double b = kFvMax * a_fl + kFvE * beta - y;
    const double c = kFvE * (a_fl - y);
    const double disc = std::sqrt(b * b - 4 * beta * c);
    return b >= 0 ? -2 * c / (b + disc) : (-b + disc) / (2 * beta);
  }
  if (y > -beta) {
    /* Concentric branch −1 < v < 0: β v² − (C (A + β) + y) v − C (A − y) = 0, the negative root. */
    const double b = kFvC * (a_fl + beta) + y;
    const double c = kFvC * (a_fl - y);
    const double disc = std::sqrt(b * b + 4 * beta * c);
    return b > 0 ? -2 * c / (b + disc) : (b - disc) / (2 * beta);
  }
  /* v ≤ −1: fV = 0, only damping. */
  return y / beta;
}

MuscleOutput compute_muscle_output(const MuscleParams& p, double mtu_length, double mtu_velocity,
                                   double fiber_length, double activation) {
  MuscleOutput o;
  const Shape sh = shape(p);
  const Geometry g = geometry(sh, mtu_length, fiber_length);
  o.fiber_length = g.fiber_length;
  o.cos_pennation = g.cos_alpha;
  o.tendon_length = g.tendon_length;
  o.tendon_strain = (g.tendon_length - p.tendon_slack_length) / p.tendon_slack_length;
  const double ft = tendon_force_strain(o.tendon_strain);
  o.tendon_force = p.max_isometric_force * ft;
  const double l = g.fiber_length / p.optimal_fiber_length;
  o.active_force_length = active_force_length(l);
  const double fp = passive_force_length(l);
  /* Force balance along the tendon: fT = (a fL fV(v) + fP + β v) cos α. */
  const double y = ft / g.cos_alpha - fp;
  double v =
      solve_normalized_fiber_velocity(activation * o.active_force_length, p.fiber_damping, y);
  const double vmax = p.optimal_fiber_length * p.max_contraction_velocity;
  if (g.fiber_length <= sh.l_min && v < 0) v = 0;
  o.normalized_fiber_velocity = v;
  o.fiber_velocity = v * vmax;
  o.force_velocity = force_velocity(v);
  o.active_fiber_force =
      p.max_isometric_force * activation * o.active_force_length * o.force_velocity;
  o.passive_fiber_force = p.max_isometric_force * fp;
  o.damping_force = p.max_isometric_force * p.fiber_damping * v;
  /* d(l_f cos α)/dt = v_f / cos α for constant thickness. */
  o.tendon_velocity = mtu_velocity - o.fiber_velocity / g.cos_alpha;
  return o;
}

EquilibriumResult compute_fiber_equilibrium(const MuscleParams& p, double mtu_length,
                                            double activation, const EquilibriumOptions& options) {
  EquilibriumResult r;
  const Shape sh = shape(p);
  const double h = sh.h;
  double lo = sh.l_min;
  const double slack_along = mtu_length - p.tendon_slack_length;
  /* Fibre length at which the tendon just reaches slack length: l_f cos α = l_mtu − l_ts. */
  double hi = slack_along > 0 ? std::sqrt(slack_along * slack_along + h * h) : lo;
  Residual rlo = static_residual(p, sh, mtu_length, activation, lo);
  Residual rhi = static_residual(p, sh, mtu_length, activation, hi);
  auto finish = [&](double lf, const Residual& res, int it) {
    r.fiber_length = lf;
    r.residual = res.value;
    r.tendon_force = res.tendon_force * p.max_isometric_force;
    r.iterations = it;
    r.converged = std::abs(res.value) <= options.tolerance;
    return r;
  };
  if (hi <= lo || rlo.value <= 0)
    return finish(lo, rlo, 0);                    // tendon slack even at the shortest fibre
  if (rhi.value >= 0) return finish(hi, rhi, 0);  // no fibre force at the slack length
  /* Safeguarded Newton on [lo, hi] with r(lo) > 0 > r(hi). */
  double x = 0.5 * (lo + hi);
  for (int it = 1; it <= options.max_iterations; ++it) {
    Residual rx = static_residual(p, sh, mtu_length, activation, x);
    if (std::abs(rx.value) <= options.tolerance) return finish(x, rx, it);
    if (rx.value > 0) {
      lo = x;
    } else {
      hi = x;
    }
    double next = rx.derivative != 0 ? x - rx.value / rx.derivative : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    x = next;
  }
  return finish(x, static_residual(p, sh, mtu_length, activation, x), options.max_iterations);
}

MuscleSensors compute_sensors(const MuscleParams& p, const MuscleOutput& out) {
  return {out.tendon_force / p.max_isometric_force, out.fiber_length / p.optimal_fiber_length,
          out.fiber_velocity / p.optimal_fiber_length};
}

}  // namespace exo::muscle
