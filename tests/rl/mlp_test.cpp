#include "rl/mlp.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <cstdint>
#include <vector>

namespace exo::rl {
namespace {

using Md = Mlp<double>::Matrix;
using Vd = Mlp<double>::Vector;

constexpr double kFdStep = 1e-6;
constexpr double kFdRelTol = 1e-6;

Md random_matrix(int r, int c, Rng& rng) {
  Md m(r, c);
  for (int j = 0; j < c; ++j)
    for (int i = 0; i < r; ++i) m(i, j) = rng.normal();
  return m;
}

/* relative error with an absolute floor so that tiny entries do not dominate */
double rel_err(double a, double b) { return std::abs(a - b) / std::max(1e-3, std::abs(a) + std::abs(b)); }

class MlpGrad : public ::testing::TestWithParam<Activation> {};

TEST_P(MlpGrad, BackwardMatchesFiniteDifferences) {
  Rng rng(7);
  MlpOptions o{{5, 8, 7, 3}, GetParam()};
  Mlp<double> net(o);
  Vd p(net.num_params());
  net.init_orthogonal(p.data(), rng);
  p += 0.1 * random_matrix(net.num_params(), 1, rng);  // non-zero biases
  const Md X = random_matrix(5, 4, rng), C = random_matrix(3, 4, rng);
  Mlp<double>::Workspace ws;
  auto loss = [&](const Vd& q) { return (net.forward(q.data(), X, ws).array() * C.array()).sum(); };
  loss(p);
  Vd g = Vd::Zero(net.num_params());
  Md dX;
  net.backward(p.data(), ws, C, g.data(), &dX);
  for (int i = 0; i < net.num_params(); ++i) {
    Vd a = p, b = p;
    a[i] += kFdStep;
    b[i] -= kFdStep;
    const double fd = (loss(a) - loss(b)) / (2 * kFdStep);
    EXPECT_LT(rel_err(fd, g[i]), kFdRelTol) << "param " << i << " fd " << fd << " analytic " << g[i];
  }
  for (int i = 0; i < X.size(); ++i) {
    Md xa = X, xb = X;
    xa.data()[i] += kFdStep;
    xb.data()[i] -= kFdStep;
    const double fd = ((net.forward(p.data(), xa, ws).array() * C.array()).sum() -
                       (net.forward(p.data(), xb, ws).array() * C.array()).sum()) /
                      (2 * kFdStep);
    EXPECT_LT(rel_err(fd, dX.data()[i]), kFdRelTol) << "input " << i;
  }
}

TEST_P(MlpGrad, InputGradientAndItsWeightGradientMatchFiniteDifferences) {
  Rng rng(11);
  MlpOptions o{{4, 6, 5, 1}, GetParam()};
  Mlp<double> net(o);
  Vd p(net.num_params());
  net.init_orthogonal(p.data(), rng);
  p += 0.2 * random_matrix(net.num_params(), 1, rng);
  const Md X = random_matrix(4, 3, rng);
  Mlp<double>::Workspace ws;
  net.forward(p.data(), X, ws);
  Md G;
  net.input_gradient(p.data(), ws, G);
  for (int i = 0; i < X.size(); ++i) {
    Md xa = X, xb = X;
    xa.data()[i] += kFdStep;
    xb.data()[i] -= kFdStep;
    const int col = i / 4;
    const double fd = (net.forward(p.data(), xa, ws)(0, col) - net.forward(p.data(), xb, ws)(0, col)) / (2 * kFdStep);
    EXPECT_LT(rel_err(fd, G.data()[i]), kFdRelTol) << "input " << i;
  }
  /* penalty P = Σ_b (‖G_b‖ − 1)², H = ∂P/∂G */
  auto penalty = [&](const Vd& q) {
    net.forward(q.data(), X, ws);
    Md g;
    net.input_gradient(q.data(), ws, g);
    return (g.colwise().norm().array() - 1.0).square().sum();
  };
  penalty(p);
  net.input_gradient(p.data(), ws, G);
  Md H = G;
  for (int b = 0; b < G.cols(); ++b) H.col(b) *= 2 * (G.col(b).norm() - 1) / G.col(b).norm();
  Vd grad = Vd::Zero(net.num_params());
  net.input_gradient_backward(p.data(), ws, H, grad.data());
  if (GetParam() == Activation::kRelu) return;  // ReLU's f'' = 0 makes only the first-order path non-zero
  for (int i = 0; i < net.num_params(); ++i) {
    Vd a = p, b = p;
    a[i] += kFdStep;
    b[i] -= kFdStep;
    const double fd = (penalty(a) - penalty(b)) / (2 * kFdStep);
    EXPECT_LT(rel_err(fd, grad[i]), kFdRelTol) << "param " << i << " fd " << fd << " analytic " << grad[i];
  }
}

INSTANTIATE_TEST_SUITE_P(Activations, MlpGrad, ::testing::Values(Activation::kTanh, Activation::kRelu),
                         [](const auto& info) { return info.param == Activation::kTanh ? "tanh" : "relu"; });

TEST(Mlp, ReluPenaltyWeightGradientMatchesFiniteDifferencesAwayFromKinks) {
  /* with ReLU the penalty depends on which units are active; small steps do not change that pattern */
  Rng rng(3);
  Mlp<double> net(MlpOptions{{3, 6, 1}, Activation::kRelu});
  Vd p(net.num_params());
  net.init_orthogonal(p.data(), rng);
  p += 0.3 * random_matrix(net.num_params(), 1, rng);
  const Md X = random_matrix(3, 5, rng);
  Mlp<double>::Workspace ws;
  auto penalty = [&](const Vd& q) {
    net.forward(q.data(), X, ws);
    Md g;
    net.input_gradient(q.data(), ws, g);
    return g.squaredNorm();
  };
  penalty(p);
  Md G;
  net.input_gradient(p.data(), ws, G);
  Vd grad = Vd::Zero(net.num_params());
  net.input_gradient_backward(p.data(), ws, 2 * G, grad.data());
  for (int i = 0; i < net.num_params(); ++i) {
    Vd a = p, b = p;
    a[i] += kFdStep;
    b[i] -= kFdStep;
    EXPECT_LT(rel_err((penalty(a) - penalty(b)) / (2 * kFdStep), grad[i]), kFdRelTol) << i;
  }
}

TEST(Mlp, OrthogonalInitHasOrthonormalRowsOrColumnsTimesGain) {
  Rng rng(5);
  MlpOptions o{{6, 10, 3}};
  o.hidden_gain = 2.0;
  o.output_gain = 0.5;
  Mlp<double> net(o);
  Vd p(net.num_params());
  net.init_orthogonal(p.data(), rng);
  Eigen::Map<const Md> W1(p.data(), 10, 6);
  EXPECT_LT((W1.transpose() * W1 - 4.0 * Md::Identity(6, 6)).norm(), 1e-12);  // tall: orthogonal columns
  Eigen::Map<const Md> W2(p.data() + 70, 3, 10);
  EXPECT_LT((W2 * W2.transpose() - 0.25 * Md::Identity(3, 3)).norm(), 1e-12);  // wide: orthogonal rows
  EXPECT_EQ(Eigen::Map<const Vd>(p.data() + 60, 10).norm(), 0.0);
}

TEST(Mlp, FloatAndDoubleAgree) {
  Rng rng(9);
  MlpOptions o{{18, 64, 64, 4}};
  Mlp<double> nd(o);
  Mlp<float> nf(o);
  Vd p(nd.num_params());
  nd.init_orthogonal(p.data(), rng);
  const Md X = random_matrix(18, 16, rng);
  Mlp<double>::Workspace wd;
  Mlp<float>::Workspace wf;
  const Eigen::VectorXf pf = p.cast<float>();
  const Md yd = nd.forward(p.data(), X, wd);
  const Eigen::MatrixXf yf = nf.forward(pf.data(), X.cast<float>(), wf);
  EXPECT_LT((yd - yf.cast<double>()).cwiseAbs().maxCoeff(), 1e-5);
}

/* the trainer runs each environment's actor and critic on its own column, on the worker that steps it: the bits
   must equal those of one batched pass over the ≤ 8 columns a rollout step evaluates */
TEST(Mlp, OneColumnAtATimeEqualsTheBatchBitForBit) {
  Rng rng(4);
  for (const Activation act : {Activation::kTanh, Activation::kRelu}) {
    MlpOptions o{{18, 512, 512, 4}, act};
    Mlp<float> net(o);
    Eigen::VectorXf p(net.num_params());
    net.init_orthogonal(p.data(), rng);
    for (const int batch : {1, 3, 8}) {
      const Eigen::MatrixXf X = random_matrix(18, batch, rng).cast<float>();
      Mlp<float>::Workspace ws_batch, ws_col;
      const Eigen::MatrixXf Y = net.forward(p.data(), X, ws_batch);
      for (int j = 0; j < batch; ++j) {
        const Eigen::MatrixXf y = net.forward(p.data(), X.col(j), ws_col);
        for (int i = 0; i < Y.rows(); ++i) EXPECT_EQ(std::bit_cast<std::uint32_t>(y(i, 0)), std::bit_cast<std::uint32_t>(Y(i, j)));
      }
    }
  }
}

/* Mlp::forward evaluates ≤ 8 columns with its own kernel (W read once for all columns); each entry must keep the
   bits of Eigen's matrix-vector product of one column, the product the trainer's networks were trained with */
template <typename T>
void expect_small_batch_bits_of_gemv(const std::vector<int>& sizes, int batch, Rng& rng) {
  using M = typename Mlp<T>::Matrix;
  using V = typename Mlp<T>::Vector;
  Mlp<T> net(MlpOptions{sizes});
  V p(net.num_params());
  for (int i = 0; i < p.size(); ++i) p[i] = static_cast<T>(rng.normal());
  const M X = random_matrix(sizes[0], batch, rng).template cast<T>();
  typename Mlp<T>::Workspace ws;
  const M Y = net.forward(p.data(), X, ws);
  M ref = X;
  int offset = 0;
  for (std::size_t k = 0; k + 1 < sizes.size(); ++k) {
    const int out = sizes[k + 1], in = sizes[k];
    Eigen::Map<const M> W(p.data() + offset, out, in);
    Eigen::Map<const V> b(p.data() + offset + out * in, out);
    offset += out * in + out;
    M next(out, batch);
    for (int j = 0; j < batch; ++j) next.col(j).noalias() = W * ref.col(j);  // Eigen's GEMV, one column
    next.colwise() += b;
    if (k + 2 < sizes.size()) next = next.array().tanh().matrix();
    ref = next;
  }
  ASSERT_EQ(Y.rows(), ref.rows());
  for (int j = 0; j < batch; ++j)
    for (int i = 0; i < Y.rows(); ++i) {
      EXPECT_EQ(std::memcmp(&Y(i, j), &ref(i, j), sizeof(T)), 0)
          << "sizes " << ::testing::PrintToString(sizes) << ", batch " << batch << ", entry (" << i << ", " << j
          << "): " << Y(i, j) << " against " << ref(i, j);
      if (std::memcmp(&Y(i, j), &ref(i, j), sizeof(T)) != 0) return;
    }
}

TEST(Mlp, SmallBatchForwardHasTheBitsOfEigensMatrixVectorProduct) {
  Rng rng(12);
  const std::vector<std::vector<int>> shapes{{18, 512, 512, 4}, {18, 512, 512, 1}, {18, 64, 64, 1}, {7, 13, 130, 3},
                                             {127, 9, 5},       {5, 200, 7, 2},    {128, 6, 1},     {3, 20, 12, 5}};
  for (const auto& sizes : shapes)
    for (int batch = 1; batch <= 8; ++batch) {
      expect_small_batch_bits_of_gemv<float>(sizes, batch, rng);
      expect_small_batch_bits_of_gemv<double>(sizes, batch, rng);
    }
}

TEST(Adam, TwoStepsMatchHandComputedValues) {
  /* one parameter, g = 0.5 then −1; lr 0.1, β = (0.9, 0.999), eps 1e-8, no clipping */
  AdamOptions o;
  o.eps = 1e-8;
  o.max_grad_norm = 0;
  AdamState<double> s;
  double p = 1.0, g = 0.5;
  update_adam(o, 0.1, s, &p, &g, 1);
  /* m̂ = 0.5, v̂ = 0.25 → step 0.1·0.5/(0.5+1e-8) */
  EXPECT_NEAR(p, 1.0 - 0.1 * 0.5 / (0.5 + 1e-8), 1e-15);
  const double p1 = p;
  g = -1.0;
  update_adam(o, 0.1, s, &p, &g, 1);
  const double m = 0.9 * 0.05 + 0.1 * -1.0, v = 0.999 * 0.00025 + 0.001 * 1.0;
  const double mh = m / (1 - 0.81), vh = v / (1 - 0.999 * 0.999);
  EXPECT_NEAR(p, p1 - 0.1 * mh / (std::sqrt(vh) + 1e-8), 1e-14);
  EXPECT_EQ(s.t, 2);
}

TEST(Adam, ClipsTheGlobalGradientNorm) {
  AdamOptions o;
  o.max_grad_norm = 1.0;
  AdamState<double> s;
  Vd p = Vd::Zero(2), g(2);
  g << 3.0, 4.0;
  const double norm = update_adam(o, 1e-3, s, p.data(), g.data(), 2);
  EXPECT_DOUBLE_EQ(norm, 5.0);
  EXPECT_NEAR(g.norm(), 1.0, 1e-6);
  EXPECT_NEAR(g[0] / g[1], 0.75, 1e-12);
}

TEST(Adam, FloatStepsRoundAsTheScalarFormula) {
  /* every element as the scalar formula in float with a correctly rounded √ (not the CPU-specific approximate
     packet root of EIGEN_FAST_MATH), whatever its position in a SIMD packet */
  constexpr int n = 1001;
  AdamOptions o;
  o.max_grad_norm = 0;
  AdamState<float> s;
  Rng rng(12);
  Eigen::VectorXf p(n), g(n);
  for (int i = 0; i < n; ++i) p[i] = static_cast<float>(rng.normal());
  std::vector<float> ref(p.data(), p.data() + n), m(n, 0.0f), v(n, 0.0f);
  const float b1 = 0.9f, b2 = 0.999f;
  for (int t = 1; t <= 3; ++t) {
    for (int i = 0; i < n; ++i) g[i] = static_cast<float>(rng.normal() * std::exp(4 * rng.uniform(-1, 1)));
    const Eigen::VectorXf gs = g;
    update_adam<float>(o, 1e-3, s, p.data(), g.data(), n);
    const float step = static_cast<float>(1e-3 / (1.0 - std::pow(0.9, t)));
    const float inv_sqrt_c2 = static_cast<float>(1.0 / std::sqrt(1.0 - std::pow(0.999, t)));
    const float eps = static_cast<float>(o.eps);
    for (int i = 0; i < n; ++i) {
      m[i] = b1 * m[i] + (1.0f - b1) * gs[i];
      v[i] = b2 * v[i] + (1.0f - b2) * (gs[i] * gs[i]);
      ref[i] = ref[i] - step * m[i] / (std::sqrt(v[i]) * inv_sqrt_c2 + eps);
    }
    for (int i = 0; i < n; ++i) ASSERT_EQ(p[i], ref[i]) << "step " << t << ", element " << i;
  }
}

TEST(MlpOptions, ValidateNamesTheProblem) {
  EXPECT_TRUE(MlpOptions{{3}}.validate().has_value());
  EXPECT_TRUE(MlpOptions({{3, 0, 1}}).validate().has_value());
  EXPECT_FALSE(MlpOptions({{3, 4, 1}}).validate().has_value());
}

}  // namespace
}  // namespace exo::rl
