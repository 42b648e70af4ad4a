#include "rl/mlp.h"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <vector>
#ifdef __AVX__
#include <immintrin.h>
#endif

#include "core/eigen_blocking.h"
#include "core/error.h"

namespace exo::rl {

std::optional<std::string> MlpOptions::validate() const {
  if (sizes.size() < 2) return "mlp: expected at least an input and an output width, got " +
                               std::to_string(sizes.size()) + " widths";
  for (int s : sizes)
    if (s < 1) return "mlp: expected widths ≥ 1, got " + std::to_string(s);
  if (!(hidden_gain > 0) || !(output_gain > 0)) return "mlp: expected positive init gains";
  return std::nullopt;
}

template <typename T>
Mlp<T>::Mlp(const MlpOptions& options) : options_(options), sizes_(options.sizes) {
  const auto err = options.validate();
  EXO_DEMAND(!err, err.value_or(""));
  pin_eigen_cache_sizes();  // before any product: the first pin of a process writes Eigen's cache sizes
  for (int k = 0; k < num_layers(); ++k) {
    offsets_.push_back(num_params_);
    num_params_ += sizes_[k + 1] * sizes_[k] + sizes_[k + 1];
  }
}

namespace {

/* batches up to this many columns are evaluated column by column (GEMV) in forward passes */
constexpr Eigen::Index kGemvColumns = 8;

/* f'(z) written in terms of a = f(z) */
template <typename T, typename M>
auto activation_slope(Activation act, const M& a) {
  using Array = Eigen::Array<T, Eigen::Dynamic, Eigen::Dynamic>;
  if (act == Activation::kTanh) return Array(T(1) - a.array().square());
  return Array((a.array() > T(0)).template cast<T>());
}

/* f''(z) in terms of a = f(z) (zero for ReLU almost everywhere) */
template <typename T, typename M>
auto activation_curvature(Activation act, const M& a) {
  using Array = Eigen::Array<T, Eigen::Dynamic, Eigen::Dynamic>;
  if (act == Activation::kTanh) return Array(T(-2) * a.array() * (T(1) - a.array().square()));
  return Array(Array::Zero(a.rows(), a.cols()));
}

/* D ⊙= f'(z) in place, without a temporary (the hot path of backprop) */
template <typename T, typename M, typename A>
void scale_by_slope(Activation act, M& D, const A& a) {
  if (act == Activation::kTanh)
    D.array() *= T(1) - a.array().square();
  else
    D.array() *= (a.array() > T(0)).template cast<T>();
}

/* out = √x elementwise, correctly rounded in every lane. Not Eigen's .sqrt(): its float packet root is rsqrtps and
   one Newton step (EIGEN_FAST_MATH), whose bits differ between CPU vendors and from the scalar root Eigen takes at
   a vector's unaligned ends (docs/architecture.md, "Determinism") */
template <typename T>
void exact_sqrt(const T* x, T* out, int n) {
  int i = 0;
#ifdef __AVX__
  if constexpr (std::is_same_v<T, float>)
    for (; i + 8 <= n; i += 8) _mm256_storeu_ps(out + i, _mm256_sqrt_ps(_mm256_loadu_ps(x + i)));
  else
    for (; i + 4 <= n; i += 4) _mm256_storeu_pd(out + i, _mm256_sqrt_pd(_mm256_loadu_pd(x + i)));
#endif
  for (; i < n; ++i) out[i] = std::sqrt(x[i]);
}

/* A = W·X for a few columns (X: in × B), reading W once for all of them, with the bits of Eigen 3.4's column-major
   matrix-vector product (general_matrix_vector_product, GeneralMatrixVector.h) taken one column at a time,
   A.col(b) = W * X.col(b). Per entry that product is: the depth in blocks (all of it below 128 columns or for one
   row, else 16, or 4 for a stride of 32000 bytes or more); in each block c = pmadd(w, x, c) from 0 on the rows its full or half
   packets cover, c += w·x on the rows left over; then a += c, a from 0. Tested against Eigen bit for bit
   (mlp_test.cpp, SmallBatchForwardHasTheBitsOfEigensMatrixVectorProduct). */
template <typename T>
void small_batch_product(const Eigen::Map<const Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>>& W,
                         const Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>& X,
                         Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>& A) {
  namespace ei = Eigen::internal;
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wignored-attributes"  // Eigen's packet types as template arguments
  using Packet = typename ei::packet_traits<T>::type;
  using Half = typename ei::unpacket_traits<Packet>::half;
  constexpr Eigen::Index kP = ei::unpacket_traits<Packet>::size, kH = ei::unpacket_traits<Half>::size;
#pragma GCC diagnostic pop
  const Eigen::Index rows = W.rows(), depth = W.cols(), ld = W.outerStride(), B = X.cols();
  EXO_DEMAND(X.rows() == depth, "mlp: small-batch product of the wrong shape");
  /* one row is Eigen's inner product instead (ProductEvaluators.h: "fallback to inner product"): one sequential sum
     over the whole depth */
  const Eigen::Index block = depth < 128 || rows == 1
                                 ? depth
                                 : (ld * static_cast<Eigen::Index>(sizeof(T)) < 32000 ? 16 : 4);
  const Eigen::Index full_rows = rows / kP * kP;
  const Eigen::Index packet_rows = full_rows + (kH < kP && rows - full_rows >= kH ? kH : 0);
  A.setZero(rows, B);
  const T* w = W.data();
  const T* x = X.data();
  T* a = A.data();
  /* blocks of the depth outermost: one block of W is a contiguous strip of columns that stays in L1 while every
     row packet reads it; the blocks' sums reach a in block order, as in Eigen's loop. A tile is RP packets of rows
     by NB columns, compile-time counts, so that its RP·NB accumulators stay in registers and enough independent
     pmadd chains run at once to hide their latency */
  auto tile = [&](auto zero, auto rp, auto nb, Eigen::Index r, Eigen::Index b0, Eigen::Index j2, Eigen::Index jend) {
    using Pk = decltype(zero);
    constexpr int RP = decltype(rp)::value, NB = decltype(nb)::value;
    constexpr Eigen::Index kS = ei::unpacket_traits<Pk>::size;
    Pk c[RP][NB];
    for (int i = 0; i < RP; ++i)
      for (int b = 0; b < NB; ++b) c[i][b] = zero;
    for (Eigen::Index j = j2; j < jend; ++j) {
      Pk wj[RP];
      for (int i = 0; i < RP; ++i) wj[i] = ei::ploadu<Pk>(w + j * ld + r + i * kS);
      for (int b = 0; b < NB; ++b) {
        const Pk xb = ei::pset1<Pk>(x[(b0 + b) * depth + j]);
        for (int i = 0; i < RP; ++i) c[i][b] = ei::pmadd(wj[i], xb, c[i][b]);
      }
    }
    for (int b = 0; b < NB; ++b)
      for (int i = 0; i < RP; ++i) {
        T* ab = a + (b0 + b) * rows + r + i * kS;
        ei::pstoreu(ab, ei::padd(ei::ploadu<Pk>(ab), c[i][b]));
      }
  };
  using One = std::integral_constant<int, 1>;
  auto packet_rows_of = [&](auto rp, auto nb, Eigen::Index b0, Eigen::Index j2, Eigen::Index jend) {
    constexpr int RP = decltype(rp)::value;
    Eigen::Index r = 0;
    for (; r + RP * kP <= full_rows; r += RP * kP) tile(ei::pset1<Packet>(T(0)), rp, nb, r, b0, j2, jend);
    for (; r < full_rows; r += kP) tile(ei::pset1<Packet>(T(0)), One{}, nb, r, b0, j2, jend);
    if (packet_rows > full_rows) tile(ei::pset1<Half>(T(0)), One{}, nb, full_rows, b0, j2, jend);
  };
  for (Eigen::Index j2 = 0; j2 < depth; j2 += block) {
    const Eigen::Index jend = std::min(j2 + block, depth);
    Eigen::Index b0 = 0;
    for (; b0 + 4 <= B; b0 += 4) packet_rows_of(std::integral_constant<int, 3>{}, std::integral_constant<int, 4>{}, b0, j2, jend);
    for (; b0 < B; ++b0) packet_rows_of(std::integral_constant<int, 8>{}, One{}, b0, j2, jend);
    for (Eigen::Index r = packet_rows; r < rows; ++r)
      for (Eigen::Index b = 0; b < B; ++b) {
        T c(0);
        for (Eigen::Index j = j2; j < jend; ++j) c += w[j * ld + r] * x[b * depth + j];
        a[b * rows + r] += c;
      }
  }
}

}  // namespace

template <typename T>
void Mlp<T>::init_orthogonal(T* params, Rng& rng) const {
  pin_eigen_cache_sizes();
  for (int k = 0; k < num_layers(); ++k) {
    const int out = sizes_[k + 1], in = sizes_[k];
    const double gain = (k + 1 == num_layers()) ? options_.output_gain : options_.hidden_gain;
    /* QR of a Gaussian (max × min) matrix; sign-corrected Q gives a uniformly random orthogonal basis */
    const int rows = std::max(out, in), cols = std::min(out, in);
    Eigen::MatrixXd a(rows, cols);
    for (int j = 0; j < cols; ++j)
      for (int i = 0; i < rows; ++i) a(i, j) = rng.normal();
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
    Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(rows, cols);
    const Eigen::MatrixXd r = qr.matrixQR().topRows(cols).template triangularView<Eigen::Upper>();
    for (int j = 0; j < cols; ++j)
      if (r(j, j) < 0) q.col(j) = -q.col(j);
    Eigen::MatrixXd w = (out >= in) ? q : Eigen::MatrixXd(q.transpose());
    Eigen::Map<Matrix>(params + offsets_[k], out, in) = (gain * w).template cast<T>();
    Eigen::Map<Vector>(params + offsets_[k] + out * in, out).setZero();
  }
}

template <typename T>
const typename Mlp<T>::Matrix& Mlp<T>::forward(const T* params, const Eigen::Ref<const Matrix>& X,
                                                Workspace& ws) const {
  pin_eigen_cache_sizes();
  EXO_DEMAND(X.rows() == input_size(), "mlp forward: input rows differ from the input width");
  const int L = num_layers();
  ws.act.resize(L + 1);
  ws.act[0] = X;
  for (int k = 0; k < L; ++k) {
    const int out = sizes_[k + 1], in = sizes_[k];
    Eigen::Map<const Matrix> W(params + offsets_[k], out, in);
    Eigen::Map<const Vector> b(params + offsets_[k] + out * in, out);
    Matrix& A = ws.act[k + 1];
    A.resize(out, X.cols());
    if (X.cols() <= kGemvColumns) {
      /* matrix-vector products, W read once for all columns: a GEMM would repack W on every call, which dominates
         for a few columns */
      small_batch_product<T>(W, ws.act[k], A);
    } else {
      A.noalias() = W * ws.act[k];
    }
    A.colwise() += b;
    if (k + 1 < L) {
      if (options_.activation == Activation::kTanh)
        A = A.array().tanh().matrix();
      else
        A = A.cwiseMax(T(0));
    }
  }
  return ws.act[L];
}

template <typename T>
void Mlp<T>::backward(const T* params, Workspace& ws, const Matrix& dY, T* grad, Matrix* dX) const {
  pin_eigen_cache_sizes();
  const int L = num_layers();
  EXO_DEMAND(static_cast<int>(ws.act.size()) == L + 1, "mlp backward: no forward pass in the workspace");
  EXO_DEMAND(dY.rows() == output_size() && dY.cols() == ws.act[0].cols(), "mlp backward: dY has the wrong size");
  ws.delta.resize(L + 1);
  ws.delta[L] = dY;
  for (int k = L - 1; k >= 0; --k) {
    const int out = sizes_[k + 1], in = sizes_[k];
    Eigen::Map<const Matrix> W(params + offsets_[k], out, in);
    Eigen::Map<Matrix> gW(grad + offsets_[k], out, in);
    Eigen::Map<Vector> gb(grad + offsets_[k] + out * in, out);
    const Matrix& D = ws.delta[k + 1];
    gW.noalias() += D * ws.act[k].transpose();
    gb += D.rowwise().sum();
    if (k > 0) {
      ws.delta[k].resize(in, D.cols());
      ws.delta[k].noalias() = W.transpose() * D;
      scale_by_slope<T>(options_.activation, ws.delta[k], ws.act[k]);
    } else if (dX) {
      dX->resize(in, D.cols());
      dX->noalias() = W.transpose() * D;
    }
  }
}

template <typename T>
void Mlp<T>::input_gradient(const T* params, Workspace& ws, Matrix& G) const {
  pin_eigen_cache_sizes();
  const int L = num_layers();
  EXO_DEMAND(output_size() == 1, "mlp input_gradient: needs a scalar-output network");
  EXO_DEMAND(static_cast<int>(ws.act.size()) == L + 1, "mlp input_gradient: no forward pass in the workspace");
  const int B = static_cast<int>(ws.act[0].cols());
  ws.u.resize(L);
  ws.d.resize(L);
  /* u[k] = ∂y/∂act[k], d[k] = ∂y/∂z[k] for hidden layers k = 1 … L-1 */
  {
    Eigen::Map<const Matrix> W(params + offsets_[L - 1], 1, sizes_[L - 1]);
    ws.u[L - 1] = W.transpose().replicate(1, B);
  }
  for (int k = L - 1; k >= 1; --k) {
    ws.d[k] = (ws.u[k].array() * activation_slope<T>(options_.activation, ws.act[k])).matrix();
    Eigen::Map<const Matrix> W(params + offsets_[k - 1], sizes_[k], sizes_[k - 1]);
    ws.u[k - 1].resize(sizes_[k - 1], B);
    ws.u[k - 1].noalias() = W.transpose() * ws.d[k];
  }
  G = ws.u[0];
}

template <typename T>
void Mlp<T>::input_gradient_backward(const T* params, Workspace& ws, const Matrix& H, T* grad) const {
  pin_eigen_cache_sizes();
  const int L = num_layers();
  EXO_DEMAND(static_cast<int>(ws.u.size()) == L, "mlp input_gradient_backward: call input_gradient first");
  EXO_DEMAND(H.rows() == input_size() && H.cols() == ws.act[0].cols(), "mlp: H has the wrong size");
  const int B = static_cast<int>(H.cols());
  /* reverse of the input-gradient pass: ubar[k] = ∂P/∂u[k], zbar[k] = direct ∂P/∂z[k] through f'(z) */
  ws.zbar.resize(L);
  Matrix ubar = H;
  for (int k = 1; k <= L - 1; ++k) {
    const int out = sizes_[k], in = sizes_[k - 1];
    Eigen::Map<const Matrix> W(params + offsets_[k - 1], out, in);
    Eigen::Map<Matrix> gW(grad + offsets_[k - 1], out, in);
    /* u[k-1] = Wᵀ d[k] */
    gW.noalias() += ws.d[k] * ubar.transpose();
    Matrix dbar(out, B);
    dbar.noalias() = W * ubar;
    /* d[k] = u[k] ⊙ f'(z[k]) */
    ubar = (dbar.array() * activation_slope<T>(options_.activation, ws.act[k])).matrix();
    ws.zbar[k] = (dbar.array() * ws.u[k].array() * activation_curvature<T>(options_.activation, ws.act[k]))
                     .matrix();
  }
  /* u[L-1] = W_Lᵀ · 1 */
  {
    Eigen::Map<Matrix> gW(grad + offsets_[L - 1], 1, sizes_[L - 1]);
    gW += ubar.rowwise().sum().transpose();
  }
  /* z[k] also feeds the forward pass: ordinary backprop with zbar injected at each hidden layer */
  Matrix abar;  // ∂P/∂act[k] through later layers
  for (int k = L - 1; k >= 1; --k) {
    const int out = sizes_[k], in = sizes_[k - 1];
    Matrix dz = ws.zbar[k];
    if (k < L - 1) dz.array() += abar.array() * activation_slope<T>(options_.activation, ws.act[k]);
    Eigen::Map<Matrix> gW(grad + offsets_[k - 1], out, in);
    Eigen::Map<Vector> gb(grad + offsets_[k - 1] + out * in, out);
    gW.noalias() += dz * ws.act[k - 1].transpose();
    gb += dz.rowwise().sum();
    if (k > 1) {
      Eigen::Map<const Matrix> W(params + offsets_[k - 1], out, in);
      abar.resize(in, B);
      abar.noalias() = W.transpose() * dz;
    }
  }
}

std::optional<std::string> AdamOptions::validate() const {
  if (!(beta1 >= 0 && beta1 < 1)) return "adam: expected 0 ≤ beta1 < 1, got " + std::to_string(beta1);
  if (!(beta2 >= 0 && beta2 < 1)) return "adam: expected 0 ≤ beta2 < 1, got " + std::to_string(beta2);
  if (!(eps > 0)) return "adam: expected eps > 0, got " + std::to_string(eps);
  if (std::isnan(max_grad_norm)) return "adam: max_grad_norm is NaN";
  return std::nullopt;
}

template <typename T>
void update_adam_range(const AdamOptions& options, double lr, double grad_norm, AdamState<T>& state, T* params,
                       T* grad, int begin, int end) {
  EXO_DEMAND(state.t >= 1 && begin >= 0 && end <= state.m.size() && begin <= end, "adam range: bad state or range");
  const int n = end - begin;
  Eigen::Map<Eigen::Matrix<T, Eigen::Dynamic, 1>> p(params + begin, n), g(grad + begin, n);
  auto m = state.m.segment(begin, n);
  auto v = state.v.segment(begin, n);
  if (options.max_grad_norm > 0 && grad_norm > options.max_grad_norm)
    g *= static_cast<T>(options.max_grad_norm / (grad_norm + 1e-6));
  const T b1 = static_cast<T>(options.beta1), b2 = static_cast<T>(options.beta2);
  m = b1 * m + (T(1) - b1) * g;
  v = b2 * v + (T(1) - b2) * g.cwiseProduct(g);
  const double c1 = 1.0 - std::pow(options.beta1, static_cast<double>(state.t));
  const double c2 = 1.0 - std::pow(options.beta2, static_cast<double>(state.t));
  /* p -= lr · m̂ / (√v̂ + eps), with m̂ = m / c1, v̂ = v / c2 (PyTorch's formula) */
  const T step = static_cast<T>(lr / c1);
  const T inv_sqrt_c2 = static_cast<T>(1.0 / std::sqrt(c2));
  const T eps = static_cast<T>(options.eps);
  thread_local std::vector<T> root;  // √v, correctly rounded (exact_sqrt)
  root.resize(static_cast<std::size_t>(n));
  exact_sqrt(v.data(), root.data(), n);
  const Eigen::Map<const Eigen::Array<T, Eigen::Dynamic, 1>> sqrt_v(root.data(), n);
  p.array() -= step * m.array() / (sqrt_v * inv_sqrt_c2 + eps);
}

template <typename T>
double update_adam(const AdamOptions& options, double lr, AdamState<T>& state, T* params, T* grad, int n) {
  if (state.m.size() != n) state.reset(n);
  const double norm = std::sqrt(static_cast<double>(Eigen::Map<Eigen::Matrix<T, Eigen::Dynamic, 1>>(grad, n).squaredNorm()));
  ++state.t;
  update_adam_range(options, lr, norm, state, params, grad, 0, n);
  return norm;
}

template class Mlp<float>;
template class Mlp<double>;
template double update_adam<float>(const AdamOptions&, double, AdamState<float>&, float*, float*, int);
template double update_adam<double>(const AdamOptions&, double, AdamState<double>&, double*, double*, int);
template void update_adam_range<float>(const AdamOptions&, double, double, AdamState<float>&, float*, float*, int,
                                       int);
template void update_adam_range<double>(const AdamOptions&, double, double, AdamState<double>&, double*, double*,
                                        int, int);

}  // namespace exo::rl
