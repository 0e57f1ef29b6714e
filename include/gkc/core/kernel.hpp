/// @file
/// Non-normalised Gaussian kernels: isotropic (eq. 5.2) and anisotropic (eq. 5.4) value types.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace gkc {

namespace internal {

template <class Scalar>
constexpr Scalar two_pi() {
  return Scalar(6.283185307179586476925286766559);
}

template <class Derived>
bool all_finite(const Eigen::DenseBase<Derived>& x) {
  return x.derived().allFinite();
}

template <class Derived>
std::string format_vector(const Eigen::DenseBase<Derived>& x) {
  std::ostringstream os;
  os << '[';
  for (Eigen::Index i = 0; i < x.size(); ++i) os << (i ? ", " : "") << x.derived()(i);
  os << ']';
  return os.str();
}

/// Throws std::invalid_argument unless mean is finite; `what` names the caller's field.
template <class Derived>
void check_mean(const Eigen::MatrixBase<Derived>& mean, const char* what) {
  if (!all_finite(mean))
    throw std::invalid_argument(std::string(what) + ": mean " + format_vector(mean) + " is not finite");
}

template <class Scalar>
void check_variance(Scalar variance, const char* what) {
  if (!(variance > Scalar(0)) || !std::isfinite(static_cast<double>(variance))) {
    std::ostringstream os;
    os << what << ": variance sigma^2 = " << variance << " must be finite and > 0";
    throw std::invalid_argument(os.str());
  }
}

/// Throws unless covariance is finite, symmetric (to a relative 1e-6 in float / 1e-10 in double)
/// and positive definite (its Cholesky factorisation succeeds with a positive diagonal).
template <class Derived>
void check_covariance(const Eigen::MatrixBase<Derived>& covariance, const char* what) {
  using Scalar = typename Derived::Scalar;
  if (covariance.rows() != covariance.cols())
    throw std::invalid_argument(std::string(what) + ": covariance is not square");
  if (!all_finite(covariance))
    throw std::invalid_argument(std::string(what) + ": covariance has a non-finite entry");
  const double tol = sizeof(Scalar) == 4 ? 1e-6 : 1e-10;
  const double scale = covariance.template cast<double>().cwiseAbs().maxCoeff();
  if ((covariance - covariance.transpose()).template cast<double>().cwiseAbs().maxCoeff() > tol * scale)
    throw std::invalid_argument(std::string(what) + ": covariance is not symmetric");
  Eigen::LLT<Eigen::MatrixXd> llt(covariance.template cast<double>());
  if (llt.info() != Eigen::Success || !(llt.matrixLLT().diagonal().array() > 0).all())
    throw std::invalid_argument(std::string(what) + ": covariance is not positive definite");
}

}  // namespace internal

/// Isotropic (univariate) non-normalised Gaussian kernel, eq. 5.2:
/// \f$G(x) = \exp(-\|x-\mu\|^2 / (2\sigma^2))\f$.
/// Invariant: mean finite, variance σ² finite and > 0 (the variance, not σ).
template <class Scalar_, int Dim_>
class Isotropic {
  static_assert(Dim_ > 0 || Dim_ == Eigen::Dynamic, "Dim must be positive or Eigen::Dynamic");

 public:
  using Scalar = Scalar_;
  static constexpr int Dim = Dim_;
  using Vector = Eigen::Matrix<Scalar, Dim, 1>;
  using Matrix = Eigen::Matrix<Scalar, Dim, Dim>;

  /// Throws std::invalid_argument on a non-finite mean or σ² ≤ 0.
  Isotropic(const Vector& mean, Scalar variance) : mean_(mean), variance_(variance) {
    internal::check_mean(mean_, "Isotropic");
    internal::check_variance(variance_, "Isotropic");
  }

  const Vector& mean() const { return mean_; }
  Scalar variance() const { return variance_; }
  Eigen::Index dim() const { return mean_.size(); }
  /// Σ = σ² I, for code that treats every kernel as anisotropic.
  Matrix covariance() const { return Matrix::Identity(dim(), dim()) * variance_; }

  /// Value of the kernel at x (eq. 5.2); 1 at the mean.
  Scalar operator()(const Vector& x) const {
    return std::exp(-(x - mean_).squaredNorm() / (Scalar(2) * variance_));
  }
  /// \f$\int G = (2\pi\sigma^2)^{n/2}\f$, the kernel's volume (one term of eq. 6.6).
  Scalar integral() const {
    return std::pow(internal::two_pi<Scalar>() * variance_, Scalar(dim()) / Scalar(2));
  }

  template <class NewScalar>
  Isotropic<NewScalar, Dim> cast() const {
    return Isotropic<NewScalar, Dim>(mean_.template cast<NewScalar>(), NewScalar(variance_));
  }

 private:
  Vector mean_;
  Scalar variance_;
};

/// Anisotropic (multivariate) non-normalised Gaussian kernel, eq. 5.4:
/// \f$G(x) = \exp(-\tfrac12 (x-\mu)^T \Sigma^{-1} (x-\mu))\f$.
/// Invariant: mean finite; Σ finite, symmetric positive definite.
template <class Scalar_, int Dim_>
class Anisotropic {
  static_assert(Dim_ > 0 || Dim_ == Eigen::Dynamic, "Dim must be positive or Eigen::Dynamic");

 public:
  using Scalar = Scalar_;
  static constexpr int Dim = Dim_;
  using Vector = Eigen::Matrix<Scalar, Dim, 1>;
  using Matrix = Eigen::Matrix<Scalar, Dim, Dim>;

  /// Throws std::invalid_argument on a non-finite mean, mismatched sizes, or a covariance that is
  /// not symmetric positive definite.
  Anisotropic(const Vector& mean, const Matrix& covariance) : mean_(mean), covariance_(covariance) {
    internal::check_mean(mean_, "Anisotropic");
    if (covariance_.rows() != mean_.size() || covariance_.cols() != mean_.size())
      throw std::invalid_argument("Anisotropic: covariance is " + std::to_string(covariance_.rows()) + "x" +
                                  std::to_string(covariance_.cols()) + " but the mean has dimension " +
                                  std::to_string(mean_.size()));
    internal::check_covariance(covariance_, "Anisotropic");
  }
  /// The isotropic kernel as an anisotropic one, Σ = σ² I (exact: eq. 5.4 degenerates to 5.2).
  explicit Anisotropic(const Isotropic<Scalar, Dim>& k) : mean_(k.mean()), covariance_(k.covariance()) {}

  const Vector& mean() const { return mean_; }
  const Matrix& covariance() const { return covariance_; }
  Eigen::Index dim() const { return mean_.size(); }

  Scalar operator()(const Vector& x) const {
    const Vector d = x - mean_;
    return std::exp(Scalar(-0.5) * d.dot(covariance_.llt().solve(d)));
  }
  /// \f$\int G = \sqrt{(2\pi)^n |\Sigma|}\f$ (eq. 6.6).
  Scalar integral() const {
    return std::sqrt(std::pow(internal::two_pi<Scalar>(), Scalar(dim())) * covariance_.determinant());
  }

  template <class NewScalar>
  Anisotropic<NewScalar, Dim> cast() const {
    return Anisotropic<NewScalar, Dim>(mean_.template cast<NewScalar>(), covariance_.template cast<NewScalar>());
  }

 private:
  Vector mean_;
  Matrix covariance_;
};

using Isotropic2f = Isotropic<float, 2>;
using Isotropic2d = Isotropic<double, 2>;
using Isotropic3f = Isotropic<float, 3>;
using Isotropic3d = Isotropic<double, 3>;
using IsotropicXd = Isotropic<double, Eigen::Dynamic>;
using Anisotropic2f = Anisotropic<float, 2>;
using Anisotropic2d = Anisotropic<double, 2>;
using Anisotropic3f = Anisotropic<float, 3>;
using Anisotropic3d = Anisotropic<double, 3>;
using AnisotropicXd = Anisotropic<double, Eigen::Dynamic>;

}  // namespace gkc
