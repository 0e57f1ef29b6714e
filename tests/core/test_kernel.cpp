// Kernel construction, validation, values and integrals (eqs. 5.2, 5.4, 6.6).
#include <catch2/catch.hpp>
#include <gkc/core.hpp>
#include <limits>

#include "core/quadrature.hpp"

TEMPLATE_TEST_CASE("kernels reject bad parameters with std::invalid_argument", "[core][errors]", float, double) {
  using S = TestType;
  using V = Eigen::Matrix<S, 3, 1>;
  using M = Eigen::Matrix<S, 3, 3>;
  using Iso = gkc::Isotropic<S, 3>;
  using Aniso = gkc::Anisotropic<S, 3>;
  const S nan = std::numeric_limits<S>::quiet_NaN(), inf = std::numeric_limits<S>::infinity();
  CHECK_THROWS_AS(Iso(V(0, nan, 0), S(1)), std::invalid_argument);
  CHECK_THROWS_AS(Iso(V(inf, 0, 0), S(1)), std::invalid_argument);
  CHECK_THROWS_AS(Iso(V::Zero(), S(0)), std::invalid_argument);
  CHECK_THROWS_AS(Iso(V::Zero(), S(-1)), std::invalid_argument);
  CHECK_THROWS_AS(Iso(V::Zero(), nan), std::invalid_argument);
  CHECK_THROWS_AS(Iso(V::Zero(), inf), std::invalid_argument);
  CHECK_THROWS_WITH(Iso(V::Zero(), S(-2)), Catch::Contains("variance"));

  M indefinite = M::Identity();
  indefinite(2, 2) = -0.1f;
  M singular = M::Identity();
  singular(1, 1) = 0;
  M asymmetric = M::Identity();
  asymmetric(0, 1) = 0.5;
  M with_nan = M::Identity();
  with_nan(1, 2) = with_nan(2, 1) = nan;
  CHECK_THROWS_WITH(Aniso(V::Zero(), indefinite), Catch::Contains("positive definite"));
  CHECK_THROWS_WITH(Aniso(V::Zero(), singular), Catch::Contains("positive definite"));
  CHECK_THROWS_WITH(Aniso(V::Zero(), asymmetric), Catch::Contains("symmetric"));
  CHECK_THROWS_WITH(Aniso(V::Zero(), with_nan), Catch::Contains("non-finite"));
  CHECK_THROWS_WITH(Aniso(V(nan, 0, 0), M::Identity()), Catch::Contains("mean"));
  CHECK_NOTHROW(Aniso(V::Zero(), M::Identity() * S(1e-6)));
}

TEST_CASE("dynamic-size kernels reject mismatched sizes", "[core][errors]") {
  CHECK_THROWS_AS(gkc::AnisotropicXd(Eigen::VectorXd::Zero(3), Eigen::MatrixXd::Identity(2, 2)),
                  std::invalid_argument);
  CHECK_THROWS_AS(gkc::AnisotropicXd(Eigen::VectorXd::Zero(2), Eigen::MatrixXd::Identity(2, 3)),
                  std::invalid_argument);
}

TEST_CASE("kernel values and integrals (eqs. 5.2, 5.4, 6.6)", "[core]") {
  const gkc::Isotropic<double, 2> iso(Eigen::Vector2d(0.1, -0.2), 0.04);
  CHECK(iso(iso.mean()) == 1.0);
  CHECK(iso(Eigen::Vector2d(0.3, -0.2)) == Approx(std::exp(-0.5)));
  Eigen::Matrix2d C;
  C << 0.05, 0.02, 0.02, 0.03;
  const gkc::Anisotropic<double, 2> an(Eigen::Vector2d(0.0, 0.1), C);
  const auto box = [](const Eigen::Vector2d& m, double r) {
    return std::make_pair(Eigen::VectorXd(m.array() - r), Eigen::VectorXd(m.array() + r));
  };
  const auto [lo, hi] = box(an.mean(), 3.0);
  const double q = gkc_test::integrate_box([&](const Eigen::VectorXd& x) { return an(Eigen::Vector2d(x)); }, lo, hi, 1e-12);
  CHECK(an.integral() == Approx(q).epsilon(1e-9));
  const auto [lo2, hi2] = box(iso.mean(), 3.0);
  const double q2 = gkc_test::integrate_box([&](const Eigen::VectorXd& x) { return iso(Eigen::Vector2d(x)); }, lo2, hi2, 1e-12);
  CHECK(iso.integral() == Approx(q2).epsilon(1e-9));
}
