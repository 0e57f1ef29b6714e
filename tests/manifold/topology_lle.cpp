#include <catch2/catch.hpp>
#include <gkc/manifold/structures.hpp>
#include <gkc/manifold/topology_lle.hpp>
#include <gkc/testing/finite_difference.hpp>
#include <gkc/testing/tolerance.hpp>

#include <Eigen/Cholesky>
#include <limits>

#include "manifold/generators.hpp"

namespace {

template <class Scalar>
using Mat = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

const gkc::StructureOptions& structure_options(int which) {
  static const gkc::StructureOptions opts[3] = {gkc::torus_options(30, 20, 3.0, 1.0), gkc::three_layer_torus_options(),
                                                gkc::three_layer_cylinder_options()};
  return opts[which];
}

const char* structure_name(int which) {
  static const char* names[3] = {"single torus (eq. 3.5)", "three-layer torus (eq. 4.2)", "three-layer cylinder (eq. 4.3)"};
  return names[which];
}

}  // namespace

TEMPLATE_TEST_CASE("topology-prior weights make the energy zero on the ideal structure, positive off it",
                   "[manifold][topology_lle]", float, double) {
  for (int which = 0; which < 3; ++which) {
    INFO(structure_name(which));
    const auto s = gkc::make_structure<TestType>(structure_options(which));
    const gkc::NeighbourMatrix nb = gkc::topology_neighbours(s);
    const auto w = gkc::topology_lle_weights(s.coordinates, nb);
    REQUIRE(w.dimension() == 3);
    for (const auto& wt : w.weights)
      CHECK((wt.colwise().sum().array().template cast<double>() - 1.0).abs().maxCoeff() < (sizeof(TestType) == 4 ? 1e-5 : 1e-12));

    const Mat<TestType>& x0 = s.coordinates;
    const double scale = x0.template cast<double>().squaredNorm();
    const double e0 = static_cast<double>(gkc::topology_lle_energy(x0, w));
    // Zero up to rounding of the coordinates and weights (relative 1e-7 in float, 1e-16 in double).
    CHECK(e0 <= (sizeof(TestType) == 4 ? 1e-9 : 1e-24) * scale);

    // Invariant under translation and per-axis scaling (weights sum to one, one weight set per axis).
    Mat<TestType> moved = x0;
    moved.col(0).array() = TestType(2) * moved.col(0).array() + TestType(0.7);
    moved.col(2).array() -= TestType(1.3);
    CHECK(static_cast<double>(gkc::topology_lle_energy(moved, w)) <= (sizeof(TestType) == 4 ? 1e-8 : 1e-23) * scale);

    // Displacing points costs energy: random noise, one point moved, or a rotation mixing axes.
    const Mat<TestType> noisy = x0 + TestType(0.05) * gkc_test::gaussian_matrix(x0.rows(), 3, 17).template cast<TestType>();
    CHECK(static_cast<double>(gkc::topology_lle_energy(noisy, w)) > 1e-4 * scale * 0.05 * 0.05);
    Mat<TestType> one = x0;
    one(123, 1) += TestType(0.1);
    CHECK(static_cast<double>(gkc::topology_lle_energy(one, w)) > 0.01 * 0.01);
    Eigen::Matrix<TestType, 3, 3> rot;
    rot << TestType(0.8), TestType(-0.6), 0, TestType(0.6), TestType(0.8), 0, 0, 0, 1;
    const Mat<TestType> rotated = x0 * rot.transpose();
    CHECK(static_cast<double>(gkc::topology_lle_energy(rotated, w)) > 1e-3 * scale * 1e-3);
  }
}

TEST_CASE("topology-prior weights solve eqs. 3.6-3.7 per dimension", "[manifold][topology_lle]") {
  const auto s = gkc::make_structure<double>(gkc::three_layer_torus_options());
  const gkc::NeighbourMatrix nb = gkc::topology_neighbours(s);
  const Eigen::Index k = nb.rows();
  SECTION("delta = 0: each coordinate is reproduced exactly by its own weights") {
    const auto w = gkc::topology_lle_weights(s.coordinates, nb);
    for (Eigen::Index tau = 0; tau < 3; ++tau)
      for (Eigen::Index i = 0; i < s.size(); i += 11) {
        double rec = 0;
        for (Eigen::Index a = 0; a < k; ++a) rec += w.weights[static_cast<std::size_t>(tau)](a, i) * s.coordinates(nb(a, i), tau);
        CHECK(rec == Approx(s.coordinates(i, tau)).margin(1e-12));
      }
  }
  SECTION("delta > 0: equals solving (C + delta I) w = 1 directly, then normalising") {
    gkc::TopologyLleWeightOptions opt;
    opt.regularization = 1e-3;
    const auto w = gkc::topology_lle_weights(s.coordinates, nb, opt);
    for (Eigen::Index tau = 0; tau < 3; ++tau)
      for (Eigen::Index i = 0; i < s.size(); i += 13) {
        Eigen::VectorXd u(k);
        for (Eigen::Index a = 0; a < k; ++a) u(a) = s.coordinates(i, tau) - s.coordinates(nb(a, i), tau);
        if (u.squaredNorm() == 0) continue;
        Eigen::MatrixXd c = u * u.transpose();  // eq. 3.6: C(j, k) = (t(i) − t(j))(t(i) − t(k))
        c.diagonal().array() += 1e-3 * c.trace();
        Eigen::VectorXd sol = c.ldlt().solve(Eigen::VectorXd::Ones(k));
        sol /= sol.sum();
        CHECK(gkc::testing::relative_error(w.weights[static_cast<std::size_t>(tau)].col(i), sol) < 1e-9);
      }
  }
  SECTION("degenerate neighbourhoods get uniform weights") {
    // Cylinder y: same-gait neighbours all share y with the point, so u = 0 when every neighbour has the same gait.
    Eigen::MatrixXd coords(5, 1);
    coords << 1.0, 1.0, 1.0, 2.0, 2.0;
    gkc::NeighbourMatrix n2(2, 5);
    n2 << 1, 0, 0, 4, 0,
          2, 2, 1, 0, 1;
    const auto w = gkc::topology_lle_weights(coords, n2);
    CHECK(w.weights[0](0, 0) == Approx(0.5));  // u = (0, 0): every weight set reconstructs; uniform
    CHECK(w.weights[0](1, 0) == Approx(0.5));
    CHECK(w.weights[0](0, 3) == Approx(1.0));  // u = (0, 1): the exact weights (1, 0)
    CHECK(w.weights[0](1, 3) == Approx(0.0).margin(1e-15));
    CHECK(w.weights[0](0, 4) == Approx(0.5));  // u = (1, 1): no affine combination reconstructs; limit δ → 0⁺
    CHECK(w.weights[0](1, 4) == Approx(0.5));
  }
}

TEMPLATE_TEST_CASE("topology_lle_energy gradient matches double central differences", "[manifold][topology_lle][gradient]",
                   float, double) {
  const auto s = gkc::make_structure<TestType>(gkc::three_layer_cylinder_options(6, 4, {0.5, 1.0, 1.5}, 0.5));
  gkc::TopologyNeighbourOptions nopt;
  nopt.within_layer = 5;
  nopt.cross_layer = 2;
  const auto w = gkc::topology_lle_weights(s.coordinates, gkc::topology_neighbours(s, nopt));
  const Eigen::Index n = s.size();
  const Mat<TestType> x = s.coordinates + TestType(0.2) * gkc_test::gaussian_matrix(n, 3, 5).cast<TestType>();
  gkc::TopologyLleWeights<double> wd{w.neighbours, {}};
  for (const auto& wt : w.weights) wd.weights.push_back(wt.template cast<double>());
  const Eigen::MatrixXd xd = x.template cast<double>();
  const Eigen::Map<const Eigen::VectorXd> xv(xd.data(), xd.size());

  Mat<TestType> j(n, 3);
  const TestType e = gkc::topology_lle_energy(x, w, j);
  auto f = [&](const Eigen::VectorXd& v) { return gkc::topology_lle_energy(Eigen::Map<const Eigen::MatrixXd>(v.data(), n, 3), wd); };
  const Eigen::VectorXd g = gkc::testing::central_difference_gradient(f, xv);
  CHECK(gkc::testing::relative_error(Eigen::Map<const Mat<TestType>>(j.data(), j.size(), 1).template cast<double>(), g) <
        gkc::testing::Tolerance<TestType>::gradient);
  CHECK(static_cast<double>(e) == Approx(f(xv)).epsilon(gkc::testing::Tolerance<TestType>::fast_vs_naive));

  const gkc::CentreIndices centres = gkc::topology_neighbours(s, nopt).col(9);  // a patch: neighbours of point 9
  Mat<TestType> jp(n, 3);
  const TestType ep = gkc::topology_lle_energy_patch(x, w, centres, jp);
  auto fp = [&](const Eigen::VectorXd& v) {
    return gkc::topology_lle_energy_patch(Eigen::Map<const Eigen::MatrixXd>(v.data(), n, 3), wd, centres);
  };
  CHECK(gkc::testing::relative_error(Eigen::Map<const Mat<TestType>>(jp.data(), jp.size(), 1).template cast<double>(),
                                     gkc::testing::central_difference_gradient(fp, xv)) < gkc::testing::Tolerance<TestType>::gradient);
  CHECK(static_cast<double>(ep) < static_cast<double>(e));

  // The sparse per-dimension matrices W_τ give the same energy: Σ_τ ‖(I − W_τ) X(:, τ)‖².
  const auto wm = gkc::topology_lle_weight_matrices(w);
  REQUIRE(wm.size() == 3);
  double e_sparse = 0;
  for (Eigen::Index tau = 0; tau < 3; ++tau)
    e_sparse += (xd.col(tau) - wm[static_cast<std::size_t>(tau)].template cast<double>() * xd.col(tau)).squaredNorm();
  CHECK(static_cast<double>(e) == Approx(e_sparse).epsilon(gkc::testing::Tolerance<TestType>::fast_vs_naive));
}

TEST_CASE("topology LLE rejects bad input", "[manifold][topology_lle][errors]") {
  const auto s = gkc::make_structure<double>(gkc::torus_options(6, 5));
  const gkc::NeighbourMatrix nb = gkc::topology_neighbours(s);
  Eigen::MatrixXd bad = s.coordinates;
  bad(3, 2) = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(gkc::topology_lle_weights(bad, nb), Catch::Contains("point 3"));
  gkc::TopologyLleWeightOptions neg;
  neg.regularization = -0.1;
  CHECK_THROWS_WITH(gkc::topology_lle_weights(s.coordinates, nb, neg), Catch::Contains("regularization"));
  gkc::NeighbourMatrix self = nb;
  self(0, 2) = 2;
  CHECK_THROWS_WITH(gkc::topology_lle_weights(s.coordinates, self), Catch::Contains("lists itself"));
  const auto w = gkc::topology_lle_weights(s.coordinates, nb);
  CHECK_THROWS_WITH(gkc::topology_lle_energy(Eigen::MatrixXd::Zero(s.size(), 2), w), Catch::Contains("latent dimensions"));
  CHECK_THROWS_WITH(gkc::topology_lle_energy(Eigen::MatrixXd::Zero(s.size() + 1, 3), w), Catch::Contains("N × d"));
  Eigen::MatrixXd nan = s.coordinates;
  nan(0, 0) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(gkc::topology_lle_energy(nan, w), Catch::Contains("point 0"));
  CHECK_THROWS_WITH(gkc::topology_lle_energy_patch(s.coordinates, w, gkc::CentreIndices::Constant(2, -1)),
                    Catch::Contains("centre 0"));
}
