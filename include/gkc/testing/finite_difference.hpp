/// @file
/// Central finite differences in double, the oracle for every analytic gradient in gkc.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

namespace gkc {
namespace testing {

/// Step for a central difference at x: cbrt(eps)·max(1, |x|), as Eigen's NumericalDiff.
inline double central_step(double x) {
  return std::cbrt(std::numeric_limits<double>::epsilon()) * std::max(1.0, std::abs(x));
}

/// Gradient of a scalar function f: R^n -> R by central differences, always in double.
/// Evaluate your float objective by casting inside f: the oracle must be more accurate
/// than the code it checks (a float oracle at float tolerance hides 1% errors).
template <class F>
Eigen::VectorXd central_difference_gradient(F&& f, const Eigen::VectorXd& x) {
  Eigen::VectorXd g(x.size());
  Eigen::VectorXd xp = x;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double h = central_step(x[i]);
    xp[i] = x[i] + h;
    const double fp = f(xp);
    xp[i] = x[i] - h;
    const double fm = f(xp);
    xp[i] = x[i];
    g[i] = (fp - fm) / (2.0 * h);
  }
  return g;
}

/// Jacobian of f: R^n -> R^m (column j = derivative with respect to x_j), central differences.
template <class F>
Eigen::MatrixXd central_difference_jacobian(F&& f, const Eigen::VectorXd& x) {
  Eigen::VectorXd xp = x;
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd J(f0.size(), x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double h = central_step(x[i]);
    xp[i] = x[i] + h;
    const Eigen::VectorXd fp = f(xp);
    xp[i] = x[i] - h;
    const Eigen::VectorXd fm = f(xp);
    xp[i] = x[i];
    J.col(i) = (fp - fm) / (2.0 * h);
  }
  return J;
}

/// Relative error ‖a − b‖ / max(‖b‖, floor): the measure every gradient test reports.
template <class A, class B>
double relative_error(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b, double floor = 1e-300) {
  return (a.template cast<double>() - b.template cast<double>()).norm() /
         std::max(b.template cast<double>().norm(), floor);
}

}  // namespace testing
}  // namespace gkc
