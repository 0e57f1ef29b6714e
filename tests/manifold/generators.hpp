// Test-only data generators for the manifold tests (fixed seeds).
#pragma once
#include <Eigen/Core>
#include <cmath>
#include <random>

namespace gkc_test {

/// A 3-D manifold sample with its known isometric 2-D parameters.
struct ManifoldSample {
  Eigen::MatrixXd points;  ///< N × 3
  Eigen::MatrixXd params;  ///< N × 2, isometric coordinates (arc length, height)
};

/// Swiss roll as scikit-learn's make_swiss_roll: t = 1.5π(1 + 2u), (t cos t, h, t sin t), h ∈ [0, height).
/// params = (arc length s(t) = ½[t√(1+t²) + asinh t], h), an isometric chart of the roll.
inline ManifoldSample swiss_roll(Eigen::Index n, double height, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ManifoldSample s{Eigen::MatrixXd(n, 3), Eigen::MatrixXd(n, 2)};
  const double pi = 3.14159265358979323846;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double t = 1.5 * pi * (1.0 + 2.0 * u(rng)), h = height * u(rng);
    s.points.row(i) << t * std::cos(t), h, t * std::sin(t);
    s.params.row(i) << 0.5 * (t * std::sqrt(1.0 + t * t) + std::asinh(t)), h;
  }
  return s;
}

/// S-curve as scikit-learn's make_s_curve: t = 3π(u − ½), (sin t, 2v, sign(t)(cos t − 1)); the
/// curve has unit speed in t, so params = (t, 2v) are isometric.
inline ManifoldSample s_curve(Eigen::Index n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ManifoldSample s{Eigen::MatrixXd(n, 3), Eigen::MatrixXd(n, 2)};
  const double pi = 3.14159265358979323846;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double t = 3.0 * pi * (u(rng) - 0.5), h = 2.0 * u(rng);
    s.points.row(i) << std::sin(t), h, (t < 0 ? -1.0 : 1.0) * (std::cos(t) - 1.0);
    s.params.row(i) << t, h;
  }
  return s;
}

/// N × D standard normal matrix.
inline Eigen::MatrixXd gaussian_matrix(Eigen::Index rows, Eigen::Index cols, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = g(rng);
  return m;
}

}  // namespace gkc_test
