// Test-only helper: a seeded observation SoG sampled around a posed articulated model.
#pragma once

#include <gkc/articulated.hpp>
#include <random>

namespace gkc_test {

/// n isotropic kernels: points drawn from the posed anisotropic kernels' Gaussians (and from
/// N(μ, σ²I) around isotropic ones), each with variance 0.02² or 0.03² m² (two octree levels)
/// and a small jitter so the SIMD path sees both uniform and mixed chunks.
template <class Scalar>
gkc::IsotropicSet<Scalar, 3> sample_observation(const gkc::ArticulatedModel<Scalar>& model, const gkc::PoseVector<Scalar>& theta,
                                                int n, unsigned seed, double scale = 1.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  const auto posed = gkc::pose_model(model, theta);
  gkc::MeansMatrix<Scalar, 3> means(3, n);
  Eigen::Array<Scalar, 1, Eigen::Dynamic> var(n);
  const Eigen::Index M = model.size();
  for (int j = 0; j < n; ++j) {
    const Eigen::Index i = Eigen::Index(j) % M;
    const Eigen::Vector3d z(g(rng), g(rng), g(rng));
    Eigen::Vector3d x;
    if (i < model.num_anisotropic()) {
      const Eigen::Matrix3d U = posed.anisotropic.frame(i).template cast<double>();
      const Eigen::Vector3d s = posed.anisotropic.eigenvalues(i).template cast<double>().cwiseSqrt();
      x = posed.anisotropic.means.col(i).template cast<double>() + U * s.cwiseProduct(z);
    } else {
      const Eigen::Index k = i - model.num_anisotropic();
      x = posed.isotropic.means.col(k).template cast<double>() + std::sqrt(double(posed.isotropic.variances[k])) * z;
    }
    means.col(j) = x.cast<Scalar>();
    const double sigma = scale * ((j / 64) % 3 == 0 ? 0.02 : 0.03) * (j % 5 == 0 ? 1.1 : 1.0);
    var[j] = Scalar(sigma * sigma);
  }
  return gkc::IsotropicSet<Scalar, 3>(means, var);
}

}  // namespace gkc_test
