// Test-only helpers shared by tests/skeleton and tests/articulated: seeded random trees and poses.
#pragma once

#include <gkc/skeleton.hpp>
#include <random>
#include <string>

namespace gkc_test {

/// A random tree of n joints: joint 0 is a root (translation + ball); the others pick a random
/// earlier parent and a kind among ball/hinge/fixed (roughly 50/35/15 %), offsets ~0.1–0.3 m.
template <class Scalar>
gkc::Skeleton<Scalar> random_tree(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  gkc::Skeleton<Scalar> s;
  s.add_joint(gkc::Joint<Scalar>{"j0", -1, gkc::JointKind::root, Eigen::Matrix<Scalar, 3, 1>(0, 0, 1), Eigen::Matrix<Scalar, 3, 1>::UnitX()});
  for (int i = 1; i < n; ++i) {
    const int parent = std::uniform_int_distribution<int>(std::max(0, i - 4), i - 1)(rng);
    const double k = u(rng);
    const gkc::JointKind kind = k < 0.5 ? gkc::JointKind::ball : k < 0.85 ? gkc::JointKind::hinge : gkc::JointKind::fixed;
    Eigen::Vector3d offset(g(rng), g(rng), g(rng));
    offset *= (0.1 + 0.2 * u(rng)) / offset.norm();
    const Eigen::Vector3d axis(g(rng), g(rng), g(rng));
    s.add_joint(gkc::Joint<Scalar>{"j" + std::to_string(i), parent, kind, offset.cast<Scalar>(), axis.cast<Scalar>()});
  }
  return s;
}

/// A random pose: translation ~N(0, 0.3²) m, quaternions ~N(0, I) scaled to norm in [0.5, 2]
/// (un-normalised on purpose), hinge pairs likewise.
template <class Scalar>
gkc::PoseVector<Scalar> random_pose(const gkc::Skeleton<Scalar>& s, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.5, 2.0);
  gkc::PoseVector<Scalar> theta = gkc::rest_pose(s);
  for (int l = 0; l < s.size(); ++l) {
    const int o = s.parameter_offset(l);
    const auto kind = s.joint(l).kind;
    int q = o, n = 0;
    if (kind == gkc::JointKind::root) {
      for (int k = 0; k < 3; ++k) theta[o + k] = Scalar(0.3 * g(rng));
      q = o + 3, n = 4;
    } else if (kind == gkc::JointKind::ball) {
      n = 4;
    } else if (kind == gkc::JointKind::hinge) {
      n = 2;
    }
    if (n == 0) continue;
    Eigen::VectorXd v(n);
    for (int k = 0; k < n; ++k) v[k] = g(rng);
    v *= u(rng) / v.norm();
    for (int k = 0; k < n; ++k) theta[q + k] = Scalar(v[k]);
  }
  return theta;
}

/// A pose near the rest pose: each rotation within ~`spread` radians of the identity.
template <class Scalar>
gkc::PoseVector<Scalar> perturbed_rest_pose(const gkc::Skeleton<Scalar>& s, double spread, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  gkc::PoseVector<Scalar> theta = gkc::rest_pose(s);
  for (int i = 0; i < theta.size(); ++i) theta[i] += Scalar(0.5 * spread * g(rng));
  if (s.joint(0).kind == gkc::JointKind::root)
    for (int k = 0; k < 3; ++k) theta[k] = Scalar(0.02 * g(rng));
  return theta;
}

}  // namespace gkc_test
