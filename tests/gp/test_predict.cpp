#include <catch2/catch.hpp>
#include <Eigen/LU>
#include <gkc/gp/predict.hpp>
#include <gkc/testing/finite_difference.hpp>
#include <gkc/testing/tolerance.hpp>

#include "gp_test_data.hpp"

TEMPLATE_TEST_CASE("prediction interpolates the training data at zero noise and its variance vanishes there",
                   "[gp][predict]", float, double) {
  using S = TestType;
  Eigen::MatrixXd z;
  const Eigen::MatrixXd y = gp_test::curve_data(15, 5, 0.0, 3, &z);
  gkc::gp::SumKernel<S, Eigen::Dynamic, gkc::gp::RbfKernel, gkc::gp::WhiteKernel> k;
  k.template part<0>() = gkc::gp::RbfKernel<S>(S(1), S(2));
  // noise far below the data: 1e-10 (double) / 1e-5 (float, whose K would not factorise below ~1e-6)
  k.template part<1>() = gkc::gp::WhiteKernel<S>(S(sizeof(S) == 8 ? 1e-10 : 1e-5));
  const gkc::gp::RowVector<S> mean = gkc::gp::RowVector<S>::Constant(5, S(0.3));
  const auto p = gkc::gp::make_predictor(k, z.cast<S>().eval(), y.cast<S>().eval(), mean);
  REQUIRE(p.report.ok);
  const auto pr = gkc::gp::predict(p, z.cast<S>().eval());
  const double tol = sizeof(S) == 8 ? 1e-6 : 2e-2;
  Eigen::MatrixXd shifted = y;
  shifted.array() += 0.3;
  CHECK(gkc::testing::relative_error(pr.mean.template cast<double>(), shifted) < tol);
  CHECK(pr.variance.cwiseAbs().maxCoeff() < S(sizeof(S) == 8 ? 1e-8 : 1e-3));
  // away from the data the variance grows towards the prior variance 1
  gkc::gp::Matrix<S> far(1, 2);
  far << S(5), S(5);
  CHECK(double(gkc::gp::predict(p, far).variance(0)) == Approx(1.0).epsilon(1e-3));
}

TEST_CASE("prediction equals the closed form of eqs. 3.12-3.13 with explicit inverses", "[gp][predict]") {
  Eigen::MatrixXd z;
  const Eigen::MatrixXd y = gp_test::curve_data(12, 4, 0.05, 3, &z);
  gkc::gp::RbfBiasWhite<double> k;
  k.part<0>() = gkc::gp::RbfKernel<double>(1.5, 0.7);
  k.part<1>() = gkc::gp::BiasKernel<double>(0.2);
  k.part<2>() = gkc::gp::WhiteKernel<double>(0.01);
  const auto p = gkc::gp::make_predictor(k, z, y, gkc::gp::RowVector<double>::Zero(4));
  const Eigen::MatrixXd xs = gp_test::noise_matrix(5, 2, 0.8, 9);
  Eigen::MatrixXd kk(12, 12);
  gkc::gp::kernel_matrix(k, z, kk);
  const Eigen::MatrixXd ks = gkc::gp::kernel_cross(k, xs, z);
  const Eigen::MatrixXd mean = ks * kk.inverse() * y;
  const Eigen::VectorXd var = (1.5 + 0.2) * Eigen::VectorXd::Ones(5) - (ks * kk.inverse() * ks.transpose()).diagonal();
  const auto pr = gkc::gp::predict(p, xs);
  CHECK(gkc::testing::relative_error(pr.mean, mean) < 1e-10);
  CHECK(gkc::testing::relative_error(pr.variance, var) < 1e-10);
  const auto noisy = gkc::gp::predict(p, xs, true);
  CHECK(gkc::testing::relative_error(noisy.variance, (var.array() + 0.01).matrix()) < 1e-10);
  CHECK_THROWS_AS(gkc::gp::predict(p, Eigen::MatrixXd::Zero(2, 3)), std::invalid_argument);
}

TEMPLATE_TEST_CASE("point prediction gradients wrt the latent point match central differences", "[gp][predict]", float, double) {
  using S = TestType;
  Eigen::MatrixXd z;
  const Eigen::MatrixXd y = gp_test::curve_data(10, 3, 0.05, 3, &z);
  z.conservativeResize(10, 3);
  z.col(2) = gp_test::noise_matrix(10, 1, 0.3, 2);
  gkc::gp::RbfLinearWhite<double> kd;
  kd.part<0>() = gkc::gp::RbfKernel<double>(1.2, 0.9);
  kd.part<1>() = gkc::gp::LinearKernel<double>(0.3);
  kd.part<2>() = gkc::gp::WhiteKernel<double>(0.02);
  const auto pd = gkc::gp::make_predictor(kd, z, y, gkc::gp::RowVector<double>::Zero(3));
  gkc::gp::RbfLinearWhite<S> ks;
  gkc::gp::set_parameters(ks, gkc::gp::parameters(kd));
  const auto ps = gkc::gp::make_predictor(ks, z.cast<S>().eval(), y.cast<S>().eval(), gkc::gp::RowVector<S>::Zero(3));
  const Eigen::Vector3d c(0.7, -0.2, 0.4);  // L = cᵀμ + 3σ²
  const Eigen::VectorXd x0 = Eigen::Vector3d(0.3, 0.5, -0.1);
  gkc::gp::PointPrediction<S> pt;
  const gkc::gp::Vector<S> xs = x0.cast<S>();
  gkc::gp::predict_point(ps, xs, pt);
  gkc::gp::Vector<S> g = gkc::gp::Vector<S>::Zero(3);
  gkc::gp::predict_point_gradient(ps, xs, pt, gkc::gp::Vector<S>(c.cast<S>()), S(3), g);
  const Eigen::VectorXd numeric = gkc::testing::central_difference_gradient(
      [&](const Eigen::VectorXd& x) {
        gkc::gp::PointPrediction<double> q;
        gkc::gp::predict_point(pd, x, q);
        return c.dot(q.mean) + 3 * q.variance;
      },
      x0);
  CHECK(gkc::testing::relative_error(g, numeric) < gkc::testing::Tolerance<S>::gradient);

  // the same predictor with the latent dimension fixed at compile time (Dim = 3)
  gkc::gp::RbfLinearWhite<S, 3> k3;
  gkc::gp::set_parameters(k3, gkc::gp::parameters(kd));
  const auto p3 = gkc::gp::make_predictor(k3, z.cast<S>().eval(), y.cast<S>().eval(), gkc::gp::RowVector<S>::Zero(3));
  gkc::gp::PointPrediction<S> pt3;
  gkc::gp::predict_point(p3, xs, pt3);
  gkc::gp::Vector<S> g3 = gkc::gp::Vector<S>::Zero(3);
  gkc::gp::predict_point_gradient(p3, xs, pt3, gkc::gp::Vector<S>(c.cast<S>()), S(3), g3);
  CHECK(gkc::testing::relative_error(g3, numeric) < gkc::testing::Tolerance<S>::gradient);
  CHECK(gkc::testing::relative_error(g3, g) < gkc::testing::Tolerance<S>::fast_vs_naive);
  CHECK(gkc::testing::relative_error(pt3.mean, pt.mean) < gkc::testing::Tolerance<S>::fast_vs_naive);
  CHECK(gkc::testing::relative_error(gkc::gp::predict(p3, z.cast<S>().eval()).mean, gkc::gp::predict(ps, z.cast<S>().eval()).mean) <
        gkc::testing::Tolerance<S>::fast_vs_naive);
  // points and training inputs of another dimension are rejected
  CHECK_THROWS_AS(gkc::gp::predict_point(p3, gkc::gp::Vector<S>::Zero(2), pt3), std::invalid_argument);
  gkc::gp::Vector<S> g2 = gkc::gp::Vector<S>::Zero(2);
  CHECK_THROWS_AS(gkc::gp::predict_point_gradient(p3, xs, pt3, gkc::gp::Vector<S>(c.cast<S>()), S(3), g2), std::invalid_argument);
  CHECK_THROWS_WITH(gkc::gp::make_predictor(k3, gkc::gp::Matrix<S>::Zero(10, 2).eval(), y.cast<S>().eval(), gkc::gp::RowVector<S>::Zero(3)),
                    Catch::Contains("Dim = 3"));
}

TEST_CASE("latent confidence grid: low variance on the training curve, high away from it", "[gp][predict]") {
  Eigen::MatrixXd z;
  const Eigen::MatrixXd y = gp_test::curve_data(20, 4, 0.0, 3, &z);
  gkc::gp::RbfBiasWhite<double> k;
  k.part<0>() = gkc::gp::RbfKernel<double>(1.0, 4.0);
  const auto p = gkc::gp::make_predictor(k, z, y, gkc::gp::RowVector<double>::Zero(4));
  const auto grid = gkc::gp::latent_confidence(p, Eigen::Vector2d(-2, -2), Eigen::Vector2d(2, 2), 21);
  REQUIRE(grid.points.rows() == 441);
  // grid point (0, 0): centre of the circle, far from data; (1, 0): on the curve
  Eigen::Index centre = 10 + 21 * 10, on = 15 + 21 * 10;
  CHECK(grid.points(on, 0) == Approx(1.0));
  CHECK(grid.variance(on) < 0.05 * grid.variance(centre));
  CHECK_THROWS_AS(gkc::gp::latent_confidence(p, Eigen::Vector2d(1, 1), Eigen::Vector2d(0, 2), 5), std::invalid_argument);
}
