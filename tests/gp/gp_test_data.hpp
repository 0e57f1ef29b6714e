// Shared synthetic data for the gp tests: observations of a known latent curve.
#pragma once

#include <gkc/gp/model.hpp>

#include <cmath>
#include <random>

namespace gp_test {

/// N frames of a closed 1-D latent curve (a circle in 2-D, phase 2πi/period) mapped to D
/// non-linear features plus Gaussian noise of standard deviation `noise`.
inline Eigen::MatrixXd curve_data(Eigen::Index n, Eigen::Index dim, double noise, unsigned seed,
                                  Eigen::MatrixXd* latent = nullptr, double period = 0) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> n01;
  if (period <= 0) period = double(n);
  Eigen::MatrixXd y(n, dim), z(n, 2);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double t = 2 * M_PI * double(i) / period;
    z(i, 0) = std::cos(t);
    z(i, 1) = std::sin(t);
    for (Eigen::Index j = 0; j < dim; ++j) {
      const double a = 0.7 * double(j + 1), b = 0.3 * double(j);
      y(i, j) = std::sin(a * z(i, 0) + b) + std::cos(0.5 * a * z(i, 1) - b) + noise * n01(gen);
    }
  }
  if (latent) *latent = z;
  return y;
}

/// Random perturbation helper (fixed seed).
inline Eigen::MatrixXd noise_matrix(Eigen::Index r, Eigen::Index c, double scale, unsigned seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> n01;
  Eigen::MatrixXd m(r, c);
  for (Eigen::Index j = 0; j < c; ++j)
    for (Eigen::Index i = 0; i < r; ++i) m(i, j) = scale * n01(gen);
  return m;
}

/// A mostly linear view of the latent circle: Y = Z A + 0.1 · curve_data (a non-linear part
/// that PCA cannot undo), 40 × 8 for the recovery tests.
inline Eigen::MatrixXd circle_view(Eigen::MatrixXd* latent) {
  const Eigen::MatrixXd nonlinear = curve_data(40, 8, 0.02, 5, latent);
  return *latent * noise_matrix(2, 8, 1.0, 21) + 0.1 * nonlinear;
}

/// Sparse per-dimension weight matrices of a ring: each point reconstructed from its two ring
/// neighbours (w = ½, ½), the same for every dimension.
inline std::vector<Eigen::SparseMatrix<double>> ring_weights(Eigen::Index n, Eigen::Index d) {
  std::vector<Eigen::Triplet<double>> t;
  for (Eigen::Index i = 0; i < n; ++i) {
    t.emplace_back(int(i), int((i + 1) % n), 0.5);
    t.emplace_back(int(i), int((i + n - 1) % n), 0.5);
  }
  Eigen::SparseMatrix<double> w(n, n);
  w.setFromTriplets(t.begin(), t.end());
  return std::vector<Eigen::SparseMatrix<double>>(std::size_t(d), w);
}

}  // namespace gp_test
