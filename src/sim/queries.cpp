// Queries of a model or a state for tests and profiling (sim.h): muscle geometry at given coordinates, mechanical
// energy, the force applied to a body, the linearization of the velocity-dependent forces, one derivative
// evaluation, and overwriting the speeds.
#include <algorithm>
#include <cmath>
#include <mutex>

#include "core/error.h"
#include "sim/sim.h"
#include "sim/sim_impl.h"

namespace exo::sim {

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
  const Model::Impl& m = *data.impl().own_model;
  const State& s = data.impl().state();
  m.system.realize(s, Stage::Dynamics);
  return m.system.calcEnergy(s);
}

std::array<double, 6> applied_force(const SimData& data, const std::string& body) {
  const Model::Impl& m = *data.impl().own_model;
  auto it = m.body_index.find(body);
  if (it == m.body_index.end()) throw InputError("applied_force", "unknown body " + body);
  const State& s = data.impl().state();
  m.system.realize(s, Stage::Dynamics);
  const SpatialVec& f = m.system.getRigidBodyForces(s, Stage::Dynamics)[it->second];
  return {f[0][0], f[0][1], f[0][2], f[1][0], f[1][1], f[1][2]};
}

Linearization linearize(const SimData& data) {
  const Model::Impl& m = *data.impl().own_model;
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
  const Model::Impl& m = *data.impl().own_model;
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
  const Model::Impl& m = *data.impl().own_model;
  State& s = data.impl().upd_state();
  for (int i = 0; i < kNumCoords; ++i) s.updU()[m.u_index[i]] = u[i];
  data.impl().reinitialize(Stage::Velocity);
}

}  // namespace exo::sim
