#include "muscle/curves.h"

#include <cmath>

#include "core/error.h"

namespace exo::muscle {
namespace {

/* Hyfydy m2012fast constants (Hyfydy user manual, muscle_force_m2012fast). */
constexpr double kLMin = 0.46899;  // fL support, lower end [l_opt]
constexpr double kLMax = 1.80528;  // fL support, upper end [l_opt]
constexpr double kFvC = 0.227;     // concentric curvature
constexpr double kFvE = 0.110;     // eccentric curvature
constexpr double kFvMax = 1.6;     // eccentric asymptote
constexpr double kP1 = 1.08027;    // passive cubic coefficient
constexpr double kP2 = 1.27368;    // passive square coefficient
constexpr double kT2 = 260.972;    // tendon square coefficient
constexpr double kT1 = 7.9706;     // tendon linear coefficient

}  // namespace

double active_force_length(double l) {
  if (l <= kLMin || l >= kLMax) return 0;
  const double d = l - 1;
  return 1.5 * d * d * d - 2.75 * d * d + 1;
}

double active_force_length_derivative(double l) {
  if (l <= kLMin || l >= kLMax) return 0;
  const double d = l - 1;
  return 4.5 * d * d - 5.5 * d;
}

double force_velocity(double v) {
  if (v <= -1) return 0;
  if (v < 0) return kFvC * (v + 1) / (kFvC - v);
  return (kFvMax * v + kFvE) / (kFvE + v);
}

double force_velocity_derivative(double v) {
  if (v <= -1) return 0;
  if (v < 0) {
    const double den = kFvC - v;
    return kFvC * (kFvC + 1) / (den * den);
  }
  const double den = kFvE + v;
  return kFvE * (kFvMax - 1) / (den * den);
}

double force_velocity_inverse(double f) {
  EXO_DEMAND(f < kFvMax, "force_velocity_inverse: f must be below the eccentric asymptote 1.6");
  if (f <= 0) return -1;
  /* Concentric: f (C − v) = C (v + 1) → v = C (f − 1) / (C + f). */
  if (f < 1) return kFvC * (f - 1) / (kFvC + f);
  /* Eccentric: f (E + v) = 1.6 v + E → v = E (f − 1) / (1.6 − f). */
  return kFvE * (f - 1) / (kFvMax - f);
}

double passive_force_length(double l) {
  if (l <= 1) return 0;
  const double d = l - 1;
  return kP1 * d * d * d + kP2 * d * d;
}

double passive_force_length_derivative(double l) {
  if (l <= 1) return 0;
  const double d = l - 1;
  return 3 * kP1 * d * d + 2 * kP2 * d;
}

double tendon_force_strain(double strain) {
  if (strain <= 0) return 0;
  return kT2 * strain * strain + kT1 * strain;
}

double tendon_force_strain_derivative(double strain) {
  if (strain <= 0) return 0;
  return 2 * kT2 * strain + kT1;
}

}  // namespace exo::muscle
