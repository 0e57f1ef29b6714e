// Test-only helper: random articulated models on random trees, identical in float and double.
#pragma once

#include <gkc/articulated.hpp>
#include <Eigen/QR>
#include <random>

#include "skeleton/random_tree.hpp"

namespace gkc_test {

/// Kernel description in double so that float and double models hold the same kernels.
struct KernelSpec {
  bool anisotropic;
  int segment;
  Eigen::Vector3d mean;
  Eigen::Matrix3d covariance;  // σ² I for isotropic ones
};

/// 2 kernels per segment near the segment's rest position: anisotropic with probability
/// p_aniso (random orientation, σ 3–10 cm), else isotropic (σ 3–6 cm). Fixed joints too.
inline std::vector<KernelSpec> random_kernels(const gkc::Skeleton<double>& s, unsigned seed, double p_aniso = 0.6) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<KernelSpec> out;
  for (int l = 0; l < s.size(); ++l) {
    for (int k = 0; k < 2; ++k) {
      KernelSpec spec;
      spec.segment = l;
      spec.anisotropic = u(rng) < p_aniso;
      spec.mean = s.rest_position(l) + 0.08 * Eigen::Vector3d(g(rng), g(rng), g(rng));
      if (spec.anisotropic) {
        Eigen::Matrix3d A = Eigen::Matrix3d::NullaryExpr([&](Eigen::Index, Eigen::Index) { return g(rng); });
        const Eigen::Matrix3d Q = A.householderQr().householderQ();
        Eigen::Vector3d sd(0.03 + 0.07 * u(rng), 0.03 + 0.07 * u(rng), 0.03 + 0.07 * u(rng));
        spec.covariance = Q * sd.cwiseProduct(sd).asDiagonal() * Q.transpose();
        spec.covariance = 0.5 * (spec.covariance + spec.covariance.transpose()).eval();
      } else {
        const double sd = 0.03 + 0.03 * u(rng);
        spec.covariance = sd * sd * Eigen::Matrix3d::Identity();
      }
      out.push_back(spec);
    }
  }
  return out;
}

template <class Scalar>
gkc::ArticulatedModel<Scalar> build_model(const gkc::Skeleton<double>& s, const std::vector<KernelSpec>& kernels) {
  gkc::ArticulatedModel<Scalar> m(s.cast<Scalar>());
  for (const auto& k : kernels) {
    if (k.anisotropic)
      m.add(gkc::Anisotropic<Scalar, 3>(k.mean.cast<Scalar>(), k.covariance.cast<Scalar>()), k.segment);
    else
      m.add(gkc::Isotropic<Scalar, 3>(k.mean.cast<Scalar>(), Scalar(k.covariance(0, 0))), k.segment);
  }
  return m;
}

/// Multiplies every quaternion / hinge pair of Θ by a random factor in [0.6, 1.7] (same rotation).
template <class Scalar>
void rescale_rotations(const gkc::Skeleton<Scalar>& s, gkc::PoseVector<Scalar>& theta, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.6, 1.7);
  for (int l = 0; l < s.size(); ++l) {
    const int o = s.parameter_offset(l);
    switch (s.joint(l).kind) {
      case gkc::JointKind::root: theta.template segment<4>(o + 3) *= Scalar(u(rng)); break;
      case gkc::JointKind::ball: theta.template segment<4>(o) *= Scalar(u(rng)); break;
      case gkc::JointKind::hinge: theta.template segment<2>(o) *= Scalar(u(rng)); break;
      case gkc::JointKind::fixed: break;
    }
  }
}

}  // namespace gkc_test
