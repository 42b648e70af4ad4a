// How SimData advances in time: the Simbody integrator of each IntegratorKind (make_integrator),
// and our own fixed-step loops on the Simbody State (kSymplecticEuler, kSemiImplicitEuler) with the
// linearization of the velocity-dependent forces that kSemiImplicitEuler takes implicitly.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "sim/sim_impl.h"

namespace exo::sim {


std::unique_ptr<SimTK::Integrator> make_integrator(const Model::Impl& m) {
  const SimOptions& o = m.options;
  std::unique_ptr<SimTK::Integrator> in;
  switch (o.integrator) {
    case IntegratorKind::kSemiExplicitEuler2:
      in = std::make_unique<SimTK::SemiExplicitEuler2Integrator>(m.system);
      break;
    case IntegratorKind::kSemiExplicitEuler:
      in = std::make_unique<SimTK::SemiExplicitEulerIntegrator>(m.system, o.fixed_step);
      break;
    case IntegratorKind::kRungeKuttaMerson:
      in = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(m.system);
      break;
    case IntegratorKind::kRungeKutta3:
      in = std::make_unique<SimTK::RungeKutta3Integrator>(m.system);
      break;
    case IntegratorKind::kSymplecticEuler:
    case IntegratorKind::kSemiImplicitEuler:
      return nullptr;  // our own loop (advance_fixed_step)
  }
  if (o.integrator != IntegratorKind::kSemiExplicitEuler) {
    in->setAccuracy(o.accuracy);
    in->setMaximumStepSize(std::min(o.max_step, o.control_step));
  }
  in->setAllowInterpolation(false);
  in->setProjectEveryStep(false);
  return in;
}

bool state_is_sane(const Model::Impl& m, const State& s) {
  const Vector& q = s.getQ();
  const Vector& u = s.getU();
  const Vector& z = s.getZ();
  const double* pq = raw(q);
  const double* pu = raw(u);
  const double* pz = raw(z);
  for (int i = 0; i < q.size(); ++i)
    if (!std::isfinite(pq[i])) return false;
  for (int i = 0; i < u.size(); ++i)
    if (!std::isfinite(pu[i]) || std::abs(pu[i]) > m.options.max_speed) return false;
  for (int i = 0; i < z.size(); ++i)
    if (!std::isfinite(pz[i])) return false;
  return true;
}

/* D = ∂f/∂u (nu × nu, Simbody's u order) of the velocity-dependent forces at s (realized to
   Velocity): Σ Jᵀ·(∂F/∂v)·J over the spheres in contact (J: the Jacobian of the contact point's
   velocity, from the carrying body's frame Jacobian in `frames`, computed there when missing) and
   the limit torques' ∂τ/∂u on the diagonal. False when nothing damps (D = 0: flight, no limit). */
bool damping_matrix(const Model::Impl& m, const State& s, SimData::Impl::FrameJacobians& frames,
                    DenseMatrix& D) {
  const int nu = s.getNU();
  D.setZero(nu, nu);
  bool damped = false;
  for (std::size_t k = 0; k < m.spheres.size(); ++k) {
    const contact::ContactForce c = m.eval_sphere(s, static_cast<int>(k));
    if (!c.in_contact) continue;
    const auto C =
        contact::compute_sphere_plane_force_velocity_jacobian(m.contact, m.spheres[k].radius, c);
    /* The body's frame Jacobian at its origin (rows ω then v, ground axes); the contact point's
       velocity rows are v − [r×]·ω, r = point − origin. */
    const MobilizedBodyIndex b = m.spheres[k].center.body;
    SimData::Impl::FrameJacobian& F = frames[b];
    if (!F.valid) {
      m.matter.calcFrameJacobian(s, b, Vec3(0), F.J);
      F.origin = m.matter.getMobilizedBody(b).getBodyTransform(s).p();
      F.valid = true;
    }
    const SimTK::Matrix& JF = F.J;  // 6 × nu
    const Vec3 r = Vec3(c.point[0], c.point[1], c.point[2]) - F.origin;
    double Jp[3][kMaxU], CJ[3][kMaxU];
    for (int j = 0; j < nu; ++j) {
      const double wx = JF(0, j), wy = JF(1, j), wz = JF(2, j);
      Jp[0][j] = JF(3, j) - (r[1] * wz - r[2] * wy);
      Jp[1][j] = JF(4, j) - (r[2] * wx - r[0] * wz);
      Jp[2][j] = JF(5, j) - (r[0] * wy - r[1] * wx);
    }
    for (int a = 0; a < 3; ++a)
      for (int j = 0; j < nu; ++j)
        CJ[a][j] = C[a][0] * Jp[0][j] + C[a][1] * Jp[1][j] + C[a][2] * Jp[2][j];
    for (int i = 0; i < nu; ++i)
      for (int j = 0; j < nu; ++j)
        D(i, j) += Jp[0][i] * CJ[0][j] + Jp[1][i] * CJ[1][j] + Jp[2][i] * CJ[2][j];
    damped = true;
  }
  for (std::size_t j = 0; j < m.limits.size(); ++j) {
    double slope = 0;
    m.eval_limit(s, static_cast<int>(j), &slope);
    if (slope == 0) continue;
    const int ui = m.u_index[m.limits[j].coord];
    D(ui, ui) += slope;
    damped = true;
  }
  return damped;
}

namespace {

/* kSemiImplicitEuler's velocity step: replaces du = h·u̇ (explicit) by the solution of
   (M − h·D)·du = h·M·u̇ (one linearization, no iteration: linearly implicit Euler in u). M and the
   frame Jacobians are refreshed when `refresh` (the first step of a control step) and reused for
   the others: any approximation of them keeps the step consistent (du → h·u̇ as h → 0; a
   W-method), and they change slowly with q. No-op when nothing damps (flight). */
void implicit_velocity_step(const Model::Impl& m, SimData::Impl& d, const State& s, double h,
                            bool refresh, double* du) {
  const int nu = s.getNU();
  if (refresh || d.mass_matrix.nrow() != nu) {
    m.matter.calcM(s, d.mass_matrix);
    for (auto& f : d.frame_jacobians) f.valid = false;
  }
  DenseMatrix D;
  if (!damping_matrix(m, s, d.frame_jacobians, D)) return;
  DenseMatrix A(nu, nu);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nu; ++j) A(i, j) = d.mass_matrix(i, j);
  const DenseVector rhs = A * Eigen::Map<const DenseVector>(du, nu);
  A -= h * D;
  Eigen::Map<DenseVector>(du, nu) = A.partialPivLu().solve(rhs);
}

}  // namespace

/* Our fixed-step loops (kSymplecticEuler, kSemiImplicitEuler): advance d.own to t_next in n equal
   steps of about fixed_step (the options make control_step a whole multiple of it): u += du and
   z += h·ż from one realization (du = h·u̇, or its semi-implicit correction), then
   q += h·N(q)·u with the new speeds — the scheme of Simbody's SemiExplicitEulerIntegrator, without
   its per-step state copies, projections and event bookkeeping. False as soon as the state is not
   sane. */
bool advance_fixed_step(SimData::Impl& d, double t_next) {
  const Model::Impl& m = *d.own_model;
  const bool implicit = m.options.integrator == IntegratorKind::kSemiImplicitEuler;
  State& s = d.own;
  const int nq = s.getNQ(), nu = s.getNU(), nz = s.getNZ();
  constexpr int kMaxZ = 64;
  EXO_DEMAND(nu <= kMaxU && nz <= kMaxZ, "fixed-step loop: state larger than its buffers");
  const double t0 = s.getTime();
  const long n = std::max(1L, std::lround((t_next - t0) / m.options.fixed_step));
  const double h = (t_next - t0) / static_cast<double>(n);
  Vector qdot(nq);
  double du[kMaxU], dz[kMaxZ];
  for (long k = 1; k <= n; ++k) {
    m.system.realize(s, Stage::Acceleration);
    ++d.own_evaluations;
    const double* ud = raw(s.getUDot());
    const double* zd = raw(s.getZDot());
    for (int i = 0; i < nu; ++i) du[i] = h * ud[i];
    for (int i = 0; i < nz; ++i) dz[i] = h * zd[i];
    if (implicit) implicit_velocity_step(m, d, s, h, k == 1, du);
    double* u = raw(s.updU());  // invalidates Velocity and above; q-dependent kinematics stay
    for (int i = 0; i < nu; ++i) u[i] += du[i];
    if (nz > 0) {
      double* z = raw(s.updZ());
      for (int i = 0; i < nz; ++i) z[i] += dz[i];
    }
    m.matter.multiplyByN(s, false, s.getU(), qdot);  // N at the old q
    double* q = raw(s.updQ());
    const double* pqd = raw(qdot);
    for (int i = 0; i < nq; ++i) q[i] += h * pqd[i];
    s.setTime(k == n ? t_next : t0 + static_cast<double>(k) * h);
    ++d.own_steps;
    if (!state_is_sane(m, s)) return false;
  }
  return true;
}

}  // namespace exo::sim
