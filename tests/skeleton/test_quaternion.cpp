#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <gkc/skeleton/quaternion.hpp>
#include <gkc/testing/finite_difference.hpp>
#include <gkc/testing/tolerance.hpp>
#include <random>

using gkc::testing::relative_error;

namespace {
Eigen::Vector4d random_quaternion(std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.3, 3.0);
  Eigen::Vector4d r(g(rng), g(rng), g(rng), g(rng));
  return r * (u(rng) / r.norm());  // deliberately not unit
}
Eigen::VectorXd flat(const Eigen::Matrix3d& m) { return Eigen::Map<const Eigen::VectorXd>(m.data(), 9); }
}  // namespace

TEST_CASE("quaternion_rotation matches Eigen's unit quaternion and is scale invariant", "[skeleton][quaternion]") {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector4d r = random_quaternion(rng);
    const Eigen::Matrix3d R = gkc::quaternion_rotation<double>(r);
    const Eigen::Quaterniond q(r[3], r[0], r[1], r[2]);  // Eigen: (w, x, y, z)
    CHECK((R - q.normalized().toRotationMatrix()).norm() < 1e-13);
    CHECK((R * R.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-13);
    CHECK(R.determinant() == Approx(1.0).margin(1e-13));
    CHECK((gkc::quaternion_rotation<double>(Eigen::Vector4d(-2.5 * r)) - R).norm() < 1e-13);
  }
  CHECK((gkc::quaternion_rotation<double>(Eigen::Vector4d(0, 0, 0, 1)) - Eigen::Matrix3d::Identity()).norm() == 0.0);
}

TEST_CASE("axis_angle_quaternion matches Eigen::AngleAxis", "[skeleton][quaternion]") {
  const Eigen::Vector3d axis = Eigen::Vector3d(1, -2, 0.5).normalized();
  for (double angle : {-2.0, 0.3, 1.7, 3.1}) {
    const Eigen::Matrix3d R = gkc::quaternion_rotation<double>(gkc::axis_angle_quaternion<double>(axis, angle));
    CHECK((R - Eigen::AngleAxisd(angle, axis).toRotationMatrix()).norm() < 1e-13);
  }
}

TEST_CASE("eq. 7.19: dR/dp of the polynomial form against central differences", "[skeleton][quaternion]") {
  std::mt19937 rng(2);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Vector4d p = random_quaternion(rng).normalized();
    const auto d = gkc::unit_quaternion_rotation_derivatives<double>(p);
    const Eigen::MatrixXd J = gkc::testing::central_difference_jacobian(
        [](const Eigen::VectorXd& x) { return flat(gkc::unit_quaternion_rotation<double>(Eigen::Vector4d(x))); }, p);
    for (int m = 0; m < 4; ++m) CHECK(relative_error(flat(d[std::size_t(m)]), J.col(m).eval()) < 1e-9);
  }
  // Eq. 7.19 as printed.
  const Eigen::Vector4d p(0.1, 0.2, 0.3, std::sqrt(1 - 0.14));
  Eigen::Matrix3d printed;
  printed << 0, 2 * p[1], 2 * p[2], 2 * p[1], -4 * p[0], -2 * p[3], 2 * p[2], 2 * p[3], -4 * p[0];
  CHECK((gkc::unit_quaternion_rotation_derivatives<double>(p)[0] - printed).norm() < 1e-15);
}

TEST_CASE("eq. 7.20: normalisation Jacobian has exponent 3, not the printed 3/2", "[skeleton][quaternion]") {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Vector4d r = random_quaternion(rng);
    const Eigen::Matrix4d J = gkc::normalisation_jacobian<double>(r);
    const Eigen::MatrixXd fd = gkc::testing::central_difference_jacobian(
        [](const Eigen::VectorXd& x) { return Eigen::VectorXd(x / x.norm()); }, r);
    CHECK(relative_error(J, fd) < 1e-9);
    CHECK((J * r).norm() < 1e-14);  // scaling r leaves p unchanged
    // The printed form δ/‖r‖ − r_m r_j/‖r‖^{3/2} disagrees whenever ‖r‖ ≠ 1.
    const double n = r.norm();
    const Eigen::Matrix4d printed = Eigen::Matrix4d::Identity() / n - r * r.transpose() / std::pow(n, 1.5);
    if (std::abs(n - 1) > 0.1) CHECK(relative_error(printed, fd) > 1e-2);
  }
}

TEMPLATE_TEST_CASE("eqs. 7.18-7.20: dR/dr against double central differences", "[skeleton][quaternion]", float, double) {
  using S = TestType;
  std::mt19937 rng(4);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector4d r = random_quaternion(rng);
    const auto qr = gkc::quaternion_rotation_and_derivatives<S>(r.cast<S>());
    CHECK(relative_error(qr.R, gkc::quaternion_rotation<double>(r)) < 10 * gkc::testing::Tolerance<S>::fast_vs_naive);
    const Eigen::MatrixXd fd = gkc::testing::central_difference_jacobian(
        [](const Eigen::VectorXd& x) { return flat(gkc::quaternion_rotation<double>(Eigen::Vector4d(x))); }, r);
    for (int j = 0; j < 4; ++j)
      CHECK(relative_error(flat(qr.dR[std::size_t(j)].template cast<double>()), fd.col(j).eval()) <
            gkc::testing::Tolerance<S>::gradient);
  }
}

TEST_CASE("dR/dr passes a first-order Taylor test on the manifold", "[skeleton][quaternion]") {
  // ‖R(r + εδ) − R(r) − ε Σ_j δ_j ∂R/∂r_j‖ must shrink as ε² (manif's JacobianTester).
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Vector4d r = random_quaternion(rng);
    const Eigen::Vector4d delta(g(rng), g(rng), g(rng), g(rng));
    const auto qr = gkc::quaternion_rotation_and_derivatives<double>(r);
    auto residual = [&](double eps) {
      Eigen::Matrix3d lin = qr.R;
      for (int j = 0; j < 4; ++j) lin += eps * delta[j] * qr.dR[std::size_t(j)];
      return (gkc::quaternion_rotation<double>(Eigen::Vector4d(r + eps * delta)) - lin).norm();
    };
    const double e1 = residual(1e-3), e2 = residual(5e-4);
    CHECK(e1 < 1e-4);
    CHECK(e2 / e1 == Approx(0.25).margin(0.02));
  }
}

TEST_CASE("a zero or non-finite quaternion is rejected with a clear message", "[skeleton][quaternion]") {
  CHECK_THROWS_WITH(gkc::quaternion_rotation<double>(Eigen::Vector4d::Zero()), Catch::Contains("zero or not finite"));
  CHECK_THROWS_AS(gkc::quaternion_rotation_and_derivatives<float>(Eigen::Vector4f::Zero()), std::invalid_argument);
  CHECK_THROWS_AS(gkc::normalisation_jacobian<double>(Eigen::Vector4d(0, 0, 0, 0)), std::invalid_argument);
  CHECK_THROWS_AS(gkc::quaternion_rotation<double>(Eigen::Vector4d(0, NAN, 0, 1)), std::invalid_argument);
  CHECK_THROWS_AS(gkc::quaternion_rotation<double>(Eigen::Vector4d(0, INFINITY, 0, 1)), std::invalid_argument);
}
