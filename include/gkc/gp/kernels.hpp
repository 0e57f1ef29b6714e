/// @file
/// Covariance functions for GP latent variable models: RBF, linear, bias, white noise and sums.
///
/// Conventions for the whole gp module: latent and data matrices are N × d / N × D with row i =
/// point i (X = [x_1 … x_N]ᵀ, Y = [y_1 … y_N]ᵀ, §3.2.2). Every hyperparameter is stored as its
/// natural logarithm in `theta` so that unconstrained optimisers keep it positive; gradients are
/// with respect to those logarithms. Gradient routines *accumulate* (+=) into their outputs and
/// read only the lower triangle (and diagonal) of the symmetric matrix G = ∂L/∂K they are given,
/// where L is any scalar function of K = K(X, X) and the full symmetric G is meant.
#pragma once

#include <gkc/core/assert.hpp>

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>

namespace gkc {
namespace gp {

template <class Scalar>
using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
template <class Scalar>
using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
template <class Scalar>
using RowVector = Eigen::Matrix<Scalar, 1, Eigen::Dynamic>;

namespace internal {
template <class T>
struct identity {
  using type = T;
};
}  // namespace internal

/// Read-only view of an N × d / N × D matrix, never used to deduce Scalar (C++17 type_identity).
template <class Scalar>
using ConstMatrixRef = typename internal::identity<Eigen::Ref<const Matrix<Scalar>>>::type;

/// RBF (squared exponential) covariance \f$k(x,x') = \sigma_f^2 \exp(-\tfrac{\gamma}{2}\|x-x'\|^2)\f$,
/// GPmat's "rbf" (variance, inverse width). theta = (ln σ_f², ln γ). Hyperprior ∏1/α applies to
/// both (Wang et al.'s GPDM: small variance, long length scale).
template <class Scalar_>
struct RbfKernel {
  using Scalar = Scalar_;
  static constexpr int num_parameters = 2;
  static const char* name() { return "rbf"; }
  static constexpr std::array<int, 2> prior_signs{{1, 1}};
  Eigen::Matrix<Scalar, 2, 1> theta = Eigen::Matrix<Scalar, 2, 1>::Zero();  ///< default σ_f² = 1, γ = 1

  RbfKernel() = default;
  RbfKernel(Scalar variance, Scalar inverse_width) { theta << std::log(variance), std::log(inverse_width); }
  Scalar variance() const { return std::exp(theta[0]); }
  Scalar inverse_width() const { return std::exp(theta[1]); }
};

/// Linear covariance \f$k(x,x') = \sigma_l^2\, x^T x'\f$; theta = (ln σ_l²). No hyperprior: ∏1/α is
/// improper at σ_l² → 0 where the likelihood stays finite, so it would be unbounded below.
template <class Scalar_>
struct LinearKernel {
  using Scalar = Scalar_;
  static constexpr int num_parameters = 1;
  static const char* name() { return "linear"; }
  static constexpr std::array<int, 1> prior_signs{{0}};
  Eigen::Matrix<Scalar, 1, 1> theta = Eigen::Matrix<Scalar, 1, 1>::Zero();  ///< default σ_l² = 1

  LinearKernel() = default;
  explicit LinearKernel(Scalar variance) { theta << std::log(variance); }
  Scalar variance() const { return std::exp(theta[0]); }
};

/// Bias (constant) covariance k(x,x') = b; theta = (ln b). No hyperprior (as LinearKernel).
template <class Scalar_>
struct BiasKernel {
  using Scalar = Scalar_;
  static constexpr int num_parameters = 1;
  static const char* name() { return "bias"; }
  static constexpr std::array<int, 1> prior_signs{{0}};
  Eigen::Matrix<Scalar, 1, 1> theta = Eigen::Matrix<Scalar, 1, 1>::Zero();  ///< default b = 1

  BiasKernel() = default;
  explicit BiasKernel(Scalar variance) { theta << std::log(variance); }
  Scalar variance() const { return std::exp(theta[0]); }
};

/// White noise \f$k(x_i,x_j) = \sigma_n^2 \delta_{ij}\f$ (index identity, not location: duplicate
/// latent points still get independent noise); theta = (ln σ_n²). It enters K(X, X) and the
/// predictive diagonal, never a cross covariance. The hyperprior 1/β is on the precision
/// β = 1/σ_n², i.e. −ln p = −ln σ_n² (sign −1), as in Wang et al.
template <class Scalar_>
struct WhiteKernel {
  using Scalar = Scalar_;
  static constexpr int num_parameters = 1;
  static const char* name() { return "white"; }
  static constexpr std::array<int, 1> prior_signs{{-1}};
  Eigen::Matrix<Scalar, 1, 1> theta = Eigen::Matrix<Scalar, 1, 1>::Constant(Scalar(std::log(1e-2)));  ///< default σ_n² = 0.01

  WhiteKernel() = default;
  explicit WhiteKernel(Scalar variance) { theta << std::log(variance); }
  Scalar variance() const { return std::exp(theta[0]); }
};

/// Sum of covariance functions (GPmat's "cmpnd"), e.g. SumKernel<RbfKernel, BiasKernel,
/// WhiteKernel>; theta is the concatenation of the parts' theta in order.
template <class Scalar_, template <class> class... Parts>
struct SumKernel {
  using Scalar = Scalar_;
  static_assert(sizeof...(Parts) >= 1, "SumKernel needs at least one part");
  std::tuple<Parts<Scalar_>...> parts;
  static constexpr int num_parameters = (Parts<Scalar>::num_parameters + ...);
  static std::string name() {
    std::string s;
    ((s += (s.empty() ? "" : "+"), s += Parts<Scalar>::name()), ...);
    return s;
  }
  template <std::size_t I>
  auto& part() { return std::get<I>(parts); }
  template <std::size_t I>
  const auto& part() const { return std::get<I>(parts); }
};

/// The same covariance function with another scalar type: rebind_scalar_t<RbfKernel<double>, float>.
template <class K, class To>
struct rebind_scalar;
template <template <class> class P, class S, class To>
struct rebind_scalar<P<S>, To> {
  using type = P<To>;
};
template <class S, template <class> class... Parts, class To>
struct rebind_scalar<SumKernel<S, Parts...>, To> {
  using type = SumKernel<To, Parts...>;
};
template <class K, class To>
using rebind_scalar_t = typename rebind_scalar<K, To>::type;

/// GPmat's default GPLVM covariance "rbf + bias + white".
template <class Scalar>
using RbfBiasWhite = SumKernel<Scalar, RbfKernel, BiasKernel, WhiteKernel>;
/// Wang et al.'s GPDM dynamics covariance "rbf + linear + white".
template <class Scalar>
using RbfLinearWhite = SumKernel<Scalar, RbfKernel, LinearKernel, WhiteKernel>;

namespace internal {

template <class F, class Tuple, std::size_t... I>
void for_each_part(Tuple& t, F&& f, std::index_sequence<I...>) {
  int offset = 0;
  ((f(std::get<I>(t), offset), offset += std::tuple_element_t<I, std::remove_const_t<Tuple>>::num_parameters), ...);
}

template <class T, class = void>
struct is_sum : std::false_type {};
template <class T>
struct is_sum<T, std::void_t<decltype(std::declval<T&>().parts)>> : std::true_type {};

// --- per-part primitives ----------------------------------------------------------------------

template <class S>
S squared_distance(const Matrix<S>& at, Eigen::Index i, const Matrix<S>& bt, Eigen::Index j) {
  S r2 = 0;
  for (Eigen::Index c = 0; c < at.rows(); ++c) {
    const S diff = at(c, i) - bt(c, j);
    r2 += diff * diff;
  }
  return r2;
}

// K += k(A, B); at/bt are d × n transposes (points contiguous).
template <class S, class Out>
void add_cross(const RbfKernel<S>& k, const Matrix<S>& at, const Matrix<S>& bt, Out& out, bool symmetric) {
  const S var = k.variance(), half_gamma = S(0.5) * k.inverse_width();
  for (Eigen::Index j = 0; j < bt.cols(); ++j)
    for (Eigen::Index i = symmetric ? j : 0; i < at.cols(); ++i) out(i, j) += var * std::exp(-half_gamma * squared_distance(at, i, bt, j));
}
template <class S, class Out>
void add_cross(const LinearKernel<S>& k, const Matrix<S>& at, const Matrix<S>& bt, Out& out, bool symmetric) {
  if (symmetric)
    out.template triangularView<Eigen::Lower>() += k.variance() * (at.transpose() * bt);
  else
    out.noalias() += k.variance() * (at.transpose() * bt);
}
template <class S, class Out>
void add_cross(const BiasKernel<S>& k, const Matrix<S>&, const Matrix<S>&, Out& out, bool symmetric) {
  if (symmetric)
    out.template triangularView<Eigen::Lower>() += Matrix<S>::Constant(out.rows(), out.cols(), k.variance());
  else
    out.array() += k.variance();
}
template <class S, class Out>
void add_cross(const WhiteKernel<S>& k, const Matrix<S>&, const Matrix<S>&, Out& out, bool symmetric) {
  if (symmetric) out.diagonal().array() += k.variance();
}

// v_i += k(a_i, a_i) including white noise.
template <class S, class Out>
void add_diag(const RbfKernel<S>& k, const Matrix<S>&, Out& v) { v.array() += k.variance(); }
template <class S, class Out>
void add_diag(const LinearKernel<S>& k, const Matrix<S>& at, Out& v) {
  v += k.variance() * at.colwise().squaredNorm().transpose();
}
template <class S, class Out>
void add_diag(const BiasKernel<S>& k, const Matrix<S>&, Out& v) { v.array() += k.variance(); }
template <class S, class Out>
void add_diag(const WhiteKernel<S>& k, const Matrix<S>&, Out& v) { v.array() += k.variance(); }

// Gradients of L(K(X,X)) given G (lower triangle read). dxt is d × N (transposed), accumulated.
template <class S>
void add_gradients(const RbfKernel<S>& k, const Matrix<S>& xt, const Eigen::Ref<const Matrix<S>>& g, Matrix<S>& dxt,
                   S* dtheta) {
  const S var = k.variance(), gamma = k.inverse_width(), half_gamma = S(0.5) * gamma;
  const Eigen::Index n = xt.cols(), d = xt.rows();
  double d_var = 0, d_gamma = 0;
  for (Eigen::Index j = 0; j < n; ++j) {
    d_var += double(g(j, j)) * double(var);
    for (Eigen::Index i = j + 1; i < n; ++i) {
      const S r2 = squared_distance(xt, i, xt, j);
      const S kij = var * std::exp(-half_gamma * r2);
      const S p = S(2) * g(i, j) * kij;  // G_ij + G_ji
      d_var += double(p);
      d_gamma -= double(p) * double(half_gamma * r2);
      const S c = gamma * p;
      for (Eigen::Index a = 0; a < d; ++a) {
        const S diff = xt(a, i) - xt(a, j);
        dxt(a, i) -= c * diff;
        dxt(a, j) += c * diff;
      }
    }
  }
  dtheta[0] += S(d_var);
  dtheta[1] += S(d_gamma);
}
template <class S>
void add_gradients(const LinearKernel<S>& k, const Matrix<S>& xt, const Eigen::Ref<const Matrix<S>>& g, Matrix<S>& dxt,
                   S* dtheta) {
  // ∂L/∂X = (G + Gᵀ) σ² X = 2σ² G X; ∂L/∂ln σ² = σ² Σ G ∘ XXᵀ = ½ Σ (∂L/∂X) ∘ X.
  const Matrix<S> gx = S(2) * k.variance() * (xt * g.template selfadjointView<Eigen::Lower>());
  dxt += gx;
  dtheta[0] += S(0.5) * (gx.array() * xt.array()).sum();
}
template <class S>
void add_gradients(const BiasKernel<S>& k, const Matrix<S>&, const Eigen::Ref<const Matrix<S>>& g, Matrix<S>&, S* dtheta) {
  double s = 0;
  for (Eigen::Index j = 0; j < g.cols(); ++j) {
    s += double(g(j, j));
    for (Eigen::Index i = j + 1; i < g.rows(); ++i) s += 2.0 * double(g(i, j));
  }
  dtheta[0] += S(s * double(k.variance()));
}
template <class S>
void add_gradients(const WhiteKernel<S>& k, const Matrix<S>&, const Eigen::Ref<const Matrix<S>>& g, Matrix<S>&, S* dtheta) {
  dtheta[0] += k.variance() * g.diagonal().sum();
}

// grad_x += Σ_j w_j ∂k(x, b_j)/∂x for one point x (d) against the columns of bt (d × N).
template <class S>
void add_cross_gradient(const RbfKernel<S>& k, const Vector<S>& x, const Matrix<S>& bt, const Vector<S>& w, Vector<S>& grad_x) {
  const S var = k.variance(), gamma = k.inverse_width();
  for (Eigen::Index j = 0; j < bt.cols(); ++j) {
    const S r2 = (x - bt.col(j)).squaredNorm();
    grad_x -= (w[j] * gamma * var * std::exp(-S(0.5) * gamma * r2)) * (x - bt.col(j));
  }
}
template <class S>
void add_cross_gradient(const LinearKernel<S>& k, const Vector<S>&, const Matrix<S>& bt, const Vector<S>& w, Vector<S>& grad_x) {
  grad_x += k.variance() * (bt * w);
}
template <class S>
void add_cross_gradient(const BiasKernel<S>&, const Vector<S>&, const Matrix<S>&, const Vector<S>&, Vector<S>&) {}
template <class S>
void add_cross_gradient(const WhiteKernel<S>&, const Vector<S>&, const Matrix<S>&, const Vector<S>&, Vector<S>&) {}

// grad_x += w ∂k(x, x)/∂x.
template <class S>
void add_diag_gradient(const RbfKernel<S>&, const Vector<S>&, S, Vector<S>&) {}
template <class S>
void add_diag_gradient(const LinearKernel<S>& k, const Vector<S>& x, S w, Vector<S>& grad_x) { grad_x += (S(2) * w * k.variance()) * x; }
template <class S>
void add_diag_gradient(const BiasKernel<S>&, const Vector<S>&, S, Vector<S>&) {}
template <class S>
void add_diag_gradient(const WhiteKernel<S>&, const Vector<S>&, S, Vector<S>&) {}

/// Calls f(part, parameter_offset) for every part of a SumKernel, or once for a single kernel.
template <class K, class F>
void visit_parts(K& k, F&& f) {
  if constexpr (is_sum<std::remove_const_t<K>>::value) {
    using Tuple = std::remove_const_t<decltype(k.parts)>;
    for_each_part(k.parts, f, std::make_index_sequence<std::tuple_size_v<Tuple>>{});
  } else {
    f(k, 0);
  }
}

}  // namespace internal

/// The hyperparameters of k (natural logarithms), concatenated over the parts of a sum.
template <class K>
Eigen::VectorXd parameters(const K& k) {
  Eigen::VectorXd out(K::num_parameters);
  internal::visit_parts(k, [&](const auto& part, int offset) {
    for (int i = 0; i < part.num_parameters; ++i) out[offset + i] = double(part.theta[i]);
  });
  return out;
}

/// Sets the hyperparameters of k (natural logarithms) from theta (K::num_parameters entries).
template <class K, class Derived>
void set_parameters(K& k, const Eigen::MatrixBase<Derived>& theta) {
  if (theta.size() != K::num_parameters)
    throw std::invalid_argument("gp::set_parameters: theta has " + std::to_string(theta.size()) +
                                " entries but the kernel has " + std::to_string(K::num_parameters));
  internal::visit_parts(k, [&](auto& part, int offset) {
    using S = typename std::remove_reference_t<decltype(part.theta)>::Scalar;
    for (int i = 0; i < part.num_parameters; ++i) part.theta[i] = S(theta[offset + i]);
  });
}

/// Returns −ln p(θ) of the GPDM hyperprior p ∝ ∏ 1/α (Wang et al.), with α the natural parameter
/// the kernel's prior_signs name, and adds its gradient with respect to θ = ln α to dtheta.
template <class K>
typename K::Scalar hyperprior(const K& k, typename K::Scalar* dtheta) {
  using S = typename K::Scalar;
  S value = 0;
  internal::visit_parts(k, [&](const auto& part, int offset) {
    for (int i = 0; i < part.num_parameters; ++i) {
      const S s = S(part.prior_signs[std::size_t(i)]);
      value += s * S(part.theta[i]);
      if (dtheta) dtheta[offset + i] += s;
    }
  });
  return value;
}

/// K = k(X, X) including white noise, N × N (full symmetric). @param x N × d.
template <class K>
void kernel_matrix(const K& k, const Eigen::Ref<const Matrix<typename K::Scalar>>& x,
                   Eigen::Ref<Matrix<typename K::Scalar>> out) {
  using S = typename K::Scalar;
  GKC_ASSERT(out.rows() == x.rows() && out.cols() == x.rows(), "kernel_matrix: output must be N × N");
  const Matrix<S> xt = x.transpose();
  out.setZero();
  internal::visit_parts(k, [&](const auto& part, int) { internal::add_cross(part, xt, xt, out, true); });
  out.template triangularView<Eigen::StrictlyUpper>() = out.transpose();
}

/// Cross covariance k(A, B) (no white noise), rows of A × rows of B.
template <class K>
Matrix<typename K::Scalar> kernel_cross(const K& k, const Eigen::Ref<const Matrix<typename K::Scalar>>& a,
                                        const Eigen::Ref<const Matrix<typename K::Scalar>>& b) {
  using S = typename K::Scalar;
  if (a.cols() != b.cols()) throw std::invalid_argument("gp::kernel_cross: A and B have different latent dimensions");
  const Matrix<S> at = a.transpose(), bt = b.transpose();
  Matrix<S> out = Matrix<S>::Zero(a.rows(), b.rows());
  internal::visit_parts(k, [&](const auto& part, int) { internal::add_cross(part, at, bt, out, false); });
  return out;
}

/// k(a_i, a_i) for every row of A, including white noise (the predictive variance of y, eq. 3.13).
template <class K>
Vector<typename K::Scalar> kernel_diagonal(const K& k, const Eigen::Ref<const Matrix<typename K::Scalar>>& a) {
  using S = typename K::Scalar;
  const Matrix<S> at = a.transpose();
  Vector<S> out = Vector<S>::Zero(a.rows());
  internal::visit_parts(k, [&](const auto& part, int) { internal::add_diag(part, at, out); });
  return out;
}

/// Chain rule through K = k(X, X): given the symmetric G = ∂L/∂K (lower triangle read), adds
/// ∂L/∂X (N × d) to dx and ∂L/∂θ (K::num_parameters) to dtheta.
template <class K>
void kernel_gradients(const K& k, const Eigen::Ref<const Matrix<typename K::Scalar>>& x,
                      const Eigen::Ref<const Matrix<typename K::Scalar>>& g, Eigen::Ref<Matrix<typename K::Scalar>> dx,
                      typename K::Scalar* dtheta) {
  using S = typename K::Scalar;
  GKC_ASSERT(g.rows() == x.rows() && g.cols() == x.rows(), "kernel_gradients: G must be N × N");
  const Matrix<S> xt = x.transpose();
  Matrix<S> dxt = Matrix<S>::Zero(x.cols(), x.rows());
  internal::visit_parts(k, [&](const auto& part, int offset) { internal::add_gradients(part, xt, g, dxt, dtheta + offset); });
  dx += dxt.transpose();
}

}  // namespace gp
}  // namespace gkc
