// Test-only: adaptive Gauss–Kronrod (G7/K15) quadrature, nested for 2-D and 3-D. It evaluates
// the integrand pointwise, so it is independent of the Gaussian product identity it checks.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <functional>

namespace gkc_test {

inline void gk15(const std::function<double(double)>& f, double a, double b, double& kronrod, double& error) {
  static constexpr std::array<double, 8> xk = {0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
                                               0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
                                               0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
                                               0.207784955007898467600689403773245, 0.000000000000000000000000000000000};
  static constexpr std::array<double, 8> wk = {0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
                                               0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
                                               0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
                                               0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
  static constexpr std::array<double, 4> wg = {0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                                               0.381830050505118944950369775488975, 0.417959183673469387755102040816327};
  const double c = 0.5 * (a + b), h = 0.5 * (b - a);
  const double fc = f(c);
  double k = wk[7] * fc, g = wg[3] * fc;
  for (int i = 0; i < 7; ++i) {
    const double f1 = f(c - h * xk[i]), f2 = f(c + h * xk[i]);
    k += wk[i] * (f1 + f2);
    if (i % 2 == 1) g += wg[i / 2] * (f1 + f2);
  }
  kronrod = k * h;
  error = std::abs((k - g) * h);
}

/// ∫_a^b f by adaptive bisection: a panel is accepted when its Kronrod–Gauss difference is
/// below its share of the absolute budget abs_tol (halved at each split).
inline double integrate_abs(const std::function<double(double)>& f, double a, double b, double abs_tol,
                            int depth = 0) {
  double k, e;
  gk15(f, a, b, k, e);
  if (depth > 50 || e <= abs_tol) return k;
  const double m = 0.5 * (a + b);
  return integrate_abs(f, a, m, 0.5 * abs_tol, depth + 1) + integrate_abs(f, m, b, 0.5 * abs_tol, depth + 1);
}

/// ∫_a^b f to a relative accuracy rel_tol of the whole integral: a first pass over 4 panels
/// estimates its size, which sets the absolute budget.
inline double integrate(const std::function<double(double)>& f, double a, double b, double rel_tol) {
  double estimate = 0, k, e;
  for (int i = 0; i < 4; ++i) {
    gk15(f, a + (b - a) * i / 4.0, a + (b - a) * (i + 1) / 4.0, k, e);
    estimate += k;
  }
  const double budget = std::max(rel_tol * std::abs(estimate), 1e-300);
  double total = 0;
  for (int i = 0; i < 4; ++i)
    total += integrate_abs(f, a + (b - a) * i / 4.0, a + (b - a) * (i + 1) / 4.0, budget / 4.0);
  return total;
}

/// ∫ over the box [lo, hi] ⊂ R^n (n = 1, 2, 3) of f(x), nested 1-D adaptive quadrature.
inline double integrate_box(const std::function<double(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& lo,
                            const Eigen::VectorXd& hi, double rel_tol) {
  const Eigen::Index n = lo.size();
  Eigen::VectorXd x(n);
  std::function<double(Eigen::Index)> level = [&](Eigen::Index k) -> double {
    return integrate(
        [&](double t) {
          x[k] = t;
          return k + 1 == n ? f(x) : level(k + 1);
        },
        lo[k], hi[k], rel_tol);
  };
  return level(0);
}

}  // namespace gkc_test
