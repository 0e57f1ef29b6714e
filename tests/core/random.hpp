// Test-only seeded generators of kernels with controlled variance ratios.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include <gkc/core.hpp>

namespace gkc_test {

/// A random rotation (QR of a Gaussian matrix, sign-fixed) in n dimensions.
template <int Dim>
Eigen::Matrix<double, Dim, Dim> random_rotation(std::mt19937& rng, int n = Dim) {
  std::normal_distribution<double> N(0, 1);
  Eigen::Matrix<double, Dim, Dim> A(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) A(i, j) = N(rng);
  Eigen::HouseholderQR<Eigen::Matrix<double, Dim, Dim>> qr(A);
  Eigen::Matrix<double, Dim, Dim> Q = qr.householderQ();
  if (Q.determinant() < 0) Q.col(0) *= -1;
  return Q;
}

/// log-uniform in [lo, hi].
inline double log_uniform(std::mt19937& rng, double lo, double hi) {
  return std::exp(std::uniform_real_distribution<double>(std::log(lo), std::log(hi))(rng));
}

/// SPD covariance R diag(λ) Rᵀ with eigenvalues log-uniform in [scale·lo, scale·hi].
template <int Dim>
Eigen::Matrix<double, Dim, Dim> random_covariance(std::mt19937& rng, double scale, double lo, double hi, int n = Dim) {
  const auto R = random_rotation<Dim>(rng, n);
  Eigen::Matrix<double, Dim, 1> lam(n);
  for (int k = 0; k < n; ++k) lam[k] = scale * log_uniform(rng, lo, hi);
  Eigen::Matrix<double, Dim, Dim> S = R * lam.asDiagonal() * R.transpose();
  return 0.5 * (S + S.transpose());
}

template <int Dim>
Eigen::Matrix<double, Dim, 1> random_vector(std::mt19937& rng, double scale, int n = Dim) {
  std::normal_distribution<double> N(0, scale);
  Eigen::Matrix<double, Dim, 1> v(n);
  for (int k = 0; k < n; ++k) v[k] = N(rng);
  return v;
}

}  // namespace gkc_test
