#include <catch2/catch.hpp>
#include <gkc/manifold/lle.hpp>
#include <gkc/manifold/trustworthiness.hpp>
#include <gkc/testing/finite_difference.hpp>
#include <gkc/testing/tolerance.hpp>

#include <Eigen/LU>
#include <limits>

#include "manifold/generators.hpp"

namespace {

template <class Scalar>
using Mat = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

// Independent oracle for one point's weights: the KKT system of
// min ‖Z w‖² + δ‖w‖² s.t. 1ᵀw = 1, i.e. [2(C + δI) 1; 1ᵀ 0][w; λ] = [0; 1], by full-pivot LU.
Eigen::VectorXd kkt_weights(const Eigen::MatrixXd& pts, const gkc::NeighbourMatrix& nb, Eigen::Index i, double rel_delta) {
  const Eigen::Index k = nb.rows();
  Eigen::MatrixXd z(pts.cols(), k);
  for (Eigen::Index a = 0; a < k; ++a) z.col(a) = (pts.row(nb(a, i)) - pts.row(i)).transpose();
  Eigen::MatrixXd c = z.transpose() * z;
  c.diagonal().array() += rel_delta * c.trace();
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(k + 1, k + 1);
  kkt.topLeftCorner(k, k) = 2 * c;
  kkt.topRightCorner(k, 1).setOnes();
  kkt.bottomLeftCorner(1, k).setOnes();
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(k + 1);
  rhs(k) = 1;
  return kkt.fullPivLu().solve(rhs).head(k);
}

// Points on a 2-D plane through (1, −2, 3) spanned by two non-axis directions, in 3-D.
Eigen::MatrixXd plane_points(Eigen::Index n, unsigned seed) {
  const Eigen::MatrixXd uv = gkc_test::gaussian_matrix(n, 2, seed);
  Eigen::Matrix<double, 2, 3> basis;
  basis << 0.6, 0.8, 0.0, -0.48, 0.36, 0.8;
  Eigen::MatrixXd p = uv * basis;
  p.rowwise() += Eigen::RowVector3d(1, -2, 3);
  return p;
}

}  // namespace

TEMPLATE_TEST_CASE("lle_weights reconstruct points on a plane exactly and sum to one", "[manifold][lle]", float, double) {
  const Mat<TestType> pts = plane_points(200, 5).cast<TestType>();
  gkc::LleWeightOptions opt;
  opt.regularization = 1e-10;  // the δ → 0 limit: exact affine reconstruction inside the plane
  const auto w = gkc::lle_weights(pts, 6, opt);
  const Eigen::MatrixXd p = pts.template cast<double>();
  // float inputs sit off the plane by their rounding (~1e-7 relative); double only by 1e-10·δ effects.
  const double tol = sizeof(TestType) == 4 ? 2e-5 : 1e-8;
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    Eigen::RowVector3d rec = Eigen::RowVector3d::Zero();
    double radius = 0;
    for (Eigen::Index a = 0; a < 6; ++a) {
      rec += static_cast<double>(w.weights(a, i)) * p.row(w.neighbours(a, i));
      radius = std::max(radius, (p.row(w.neighbours(a, i)) - p.row(i)).norm());
    }
    INFO("point " << i);
    CHECK((rec - p.row(i)).norm() <= tol * radius);
    CHECK(std::abs(w.weights.col(i).template cast<double>().sum() - 1.0) <= (sizeof(TestType) == 4 ? 1e-6 : 1e-13));
  }
}

TEST_CASE("lle_weights equal the constrained least-squares (KKT) solution", "[manifold][lle]") {
  const Eigen::MatrixXd pts = gkc_test::gaussian_matrix(120, 5, 21);
  const gkc::NeighbourMatrix nb = gkc::nearest_neighbours(pts, 8);
  SECTION("regularised (default, always)") {
    const auto w = gkc::lle_weights(pts, nb);
    for (Eigen::Index i = 0; i < pts.rows(); ++i)
      CHECK(gkc::testing::relative_error(w.weights.col(i), kkt_weights(pts, nb, i, 1e-3)) < 1e-10);
  }
  SECTION("Roweis-Saul rule: K = 8 > D = 5 regularises") {
    gkc::LleWeightOptions opt;
    opt.policy = gkc::Regularization::when_k_exceeds_dimension;
    opt.regularization = 1e-2;
    const auto w = gkc::lle_weights(pts, nb, opt);
    for (Eigen::Index i = 0; i < pts.rows(); ++i)
      CHECK(gkc::testing::relative_error(w.weights.col(i), kkt_weights(pts, nb, i, 1e-2)) < 1e-10);
  }
  SECTION("Roweis-Saul rule: K = 4 <= D = 5 does not regularise") {
    gkc::LleWeightOptions opt;
    opt.policy = gkc::Regularization::when_k_exceeds_dimension;
    const gkc::NeighbourMatrix nb4 = nb.topRows(4);
    const auto w = gkc::lle_weights(pts, nb4, opt);
    for (Eigen::Index i = 0; i < pts.rows(); ++i)
      CHECK(gkc::testing::relative_error(w.weights.col(i), kkt_weights(pts, nb4, i, 0.0)) < 1e-9);
  }
}

TEMPLATE_TEST_CASE("lle_energy gradient matches double central differences", "[manifold][lle][gradient]", float, double) {
  const Eigen::MatrixXd data = gkc_test::gaussian_matrix(40, 6, 3);
  const auto w = gkc::lle_weights(data.cast<TestType>().eval(), 5);
  const Mat<TestType> x = gkc_test::gaussian_matrix(40, 3, 4).cast<TestType>();
  Mat<TestType> j(40, 3);
  const TestType e = gkc::lle_energy(x, w, j);
  // Oracle in double with the same (cast) weights.
  gkc::LleWeights<double> wd{w.neighbours, w.weights.template cast<double>()};
  auto f = [&](const Eigen::VectorXd& v) { return gkc::lle_energy(Eigen::Map<const Eigen::MatrixXd>(v.data(), 40, 3), wd); };
  const Eigen::MatrixXd xd = x.template cast<double>();
  const Eigen::VectorXd g = gkc::testing::central_difference_gradient(f, Eigen::Map<const Eigen::VectorXd>(xd.data(), xd.size()));
  const Eigen::VectorXd ja = Eigen::Map<const Mat<TestType>>(j.data(), j.size(), 1).template cast<double>();
  CHECK(gkc::testing::relative_error(ja, g) < gkc::testing::Tolerance<TestType>::gradient);
  CHECK(std::abs(static_cast<double>(e) - f(Eigen::Map<const Eigen::VectorXd>(xd.data(), xd.size()))) <=
        gkc::testing::Tolerance<TestType>::fast_vs_naive * std::abs(static_cast<double>(e)));

  // Patch energy: only the listed centres' terms, gradient still N × d.
  gkc::CentreIndices centres(4);
  centres << 3, 17, 0, 39;
  Mat<TestType> jp(40, 3);
  gkc::lle_energy_patch(x, w, centres, jp);
  auto fp = [&](const Eigen::VectorXd& v) {
    return gkc::lle_energy_patch(Eigen::Map<const Eigen::MatrixXd>(v.data(), 40, 3), wd, centres);
  };
  const Eigen::VectorXd gp = gkc::testing::central_difference_gradient(fp, Eigen::Map<const Eigen::VectorXd>(xd.data(), xd.size()));
  CHECK(gkc::testing::relative_error(Eigen::Map<const Mat<TestType>>(jp.data(), jp.size(), 1).template cast<double>(), gp) <
        gkc::testing::Tolerance<TestType>::gradient);
}

TEST_CASE("lle_energy equals the quadratic form of the cost matrix (I-W)^T(I-W)", "[manifold][lle]") {
  const Eigen::MatrixXd data = gkc_test::gaussian_matrix(60, 4, 8);
  const auto w = gkc::lle_weights(data, 7);
  const Eigen::MatrixXd x = gkc_test::gaussian_matrix(60, 2, 9);
  const Eigen::SparseMatrix<double> m = gkc::lle_cost_matrix(w);
  CHECK(std::abs(gkc::lle_energy(x, w) - (x.transpose() * m * x).trace()) < 1e-10 * gkc::lle_energy(x, w));
  CHECK((m * Eigen::VectorXd::Ones(60)).norm() < 1e-12);  // rows of W sum to one
  CHECK((Eigen::MatrixXd(m) - Eigen::MatrixXd(m).transpose()).norm() == 0.0);
  // The sparse W reproduces the reconstructions Σ_j w_ij x_j.
  const Eigen::SparseMatrix<double, Eigen::RowMajor> wm = gkc::lle_weight_matrix(w);
  CHECK(wm.nonZeros() == 60 * 7);
  CHECK((Eigen::VectorXd(wm * Eigen::VectorXd::Ones(60)).array() - 1.0).abs().maxCoeff() < 1e-12);
  CHECK(((x - wm * x).squaredNorm() - gkc::lle_energy(x, w)) < 1e-12 * gkc::lle_energy(x, w));
  // Patch over all points equals the full energy.
  const gkc::CentreIndices all = gkc::CentreIndices::LinSpaced(60, 0, 59);
  CHECK(gkc::lle_energy_patch(x, w, all) == Approx(gkc::lle_energy(x, w)).epsilon(1e-12));
}

TEST_CASE("LLE embeds a swiss roll and an S-curve preserving neighbourhoods", "[manifold][lle][embedding]") {
  SECTION("swiss roll") {
    const auto s = gkc_test::swiss_roll(1000, 21.0, 42);
    const auto e = gkc::lle(s.points, 12, 2);
    REQUIRE(e.converged);
    CHECK_FALSE(e.degenerate);
    CHECK(e.method == gkc::EigenMethod::sparse);
    const double t = gkc::trustworthiness(s.params, e.coordinates, 10);
    INFO("trustworthiness " << t);
    CHECK(t >= 0.95);
    // Constraints of step 3: zero mean, (1/N) YᵀY = I.
    CHECK(e.coordinates.colwise().mean().norm() < 1e-10);
    CHECK((e.coordinates.transpose() * e.coordinates / 1000.0 - Eigen::Matrix2d::Identity()).norm() < 1e-8);
    // A naive 2-D view of the roll (dropping z overlays its turns) scores clearly lower.
    const double naive = gkc::trustworthiness(s.params, s.points.leftCols(2), 10);
    INFO("x-y projection " << naive);
    CHECK(naive < t - 0.02);
  }
  SECTION("S-curve, dense and sparse eigensolvers agree") {
    const auto s = gkc_test::s_curve(800, 7);
    gkc::LleEmbeddingOptions dense, sparse;
    dense.eigen.method = gkc::EigenMethod::dense;
    sparse.eigen.method = gkc::EigenMethod::sparse;
    const auto ed = gkc::lle(s.points, 12, 2, dense);
    const auto es = gkc::lle(s.points, 12, 2, sparse);
    REQUIRE(es.converged);
    const double t = gkc::trustworthiness(s.params, es.coordinates, 10);
    INFO("trustworthiness " << t);
    CHECK(t >= 0.95);
    CHECK(gkc::testing::relative_error(es.eigenvalues, ed.eigenvalues) < 1e-6);
    // Same subspace (columns may differ in sign only, eigenvalues being distinct).
    for (Eigen::Index c = 0; c < 2; ++c)
      CHECK(std::abs(es.coordinates.col(c).dot(ed.coordinates.col(c))) / 800.0 == Approx(1.0).epsilon(1e-6));
  }
}

TEST_CASE("LLE detects a disconnected neighbourhood graph", "[manifold][lle][embedding]") {
  // Two far-apart clusters with k = 5: each point's neighbours stay in its own cluster.
  Eigen::MatrixXd pts = gkc_test::gaussian_matrix(80, 3, 31);
  pts.bottomRows(40).array() += 1000.0;
  const auto e = gkc::lle(pts, 5, 2);
  CHECK(e.degenerate);
}

TEST_CASE("lle_weights and lle reject bad input with clear messages", "[manifold][lle][errors]") {
  const Eigen::MatrixXd pts = gkc_test::gaussian_matrix(10, 3, 2);
  SECTION("k >= N") {
    CHECK_THROWS_WITH(gkc::lle_weights(pts, 10), Catch::Contains("k = 10"));
    CHECK_THROWS_AS(gkc::lle(pts, 12, 2), std::invalid_argument);
  }
  SECTION("NaN") {
    Eigen::MatrixXd bad = pts;
    bad(7, 1) = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH(gkc::lle_weights(bad, 3), Catch::Contains("point 7"));
    gkc::NeighbourMatrix nb = gkc::nearest_neighbours(pts, 3);
    CHECK_THROWS_WITH(gkc::lle_weights(bad, nb), Catch::Contains("point 7"));
  }
  SECTION("duplicates: all neighbours coincide with the point") {
    Eigen::MatrixXd dup = pts;
    for (int r = 1; r <= 4; ++r) dup.row(r) = dup.row(0);
    CHECK_THROWS_WITH(gkc::lle_weights(dup, 3), Catch::Contains("point 0") && Catch::Contains("singular") &&
                                                    Catch::Contains("duplicate"));
  }
  SECTION("duplicates without regularisation") {
    Eigen::MatrixXd dup = pts;
    dup.row(5) = dup.row(2);
    gkc::LleWeightOptions never;
    never.policy = gkc::Regularization::never;
    CHECK_THROWS_WITH(gkc::lle_weights(dup, 3, never), Catch::Contains("singular"));
    CHECK_NOTHROW(gkc::lle_weights(dup, 3));  // the default regularisation copes
  }
  SECTION("malformed neighbour sets") {
    gkc::NeighbourMatrix nb = gkc::nearest_neighbours(pts, 3);
    gkc::NeighbourMatrix self = nb;
    self(1, 4) = 4;
    CHECK_THROWS_WITH(gkc::lle_weights(pts, self), Catch::Contains("point 4 lists itself"));
    gkc::NeighbourMatrix twice = nb;
    twice(2, 6) = twice(0, 6);
    CHECK_THROWS_WITH(gkc::lle_weights(pts, twice), Catch::Contains("twice"));
    gkc::NeighbourMatrix out = nb;
    out(0, 1) = 10;
    CHECK_THROWS_WITH(gkc::lle_weights(pts, out), Catch::Contains("outside [0, 10)"));
    CHECK_THROWS_WITH(gkc::lle_weights(pts, gkc::NeighbourMatrix(nb.leftCols(9))), Catch::Contains("K × N"));
  }
  SECTION("bad options and energy arguments") {
    gkc::LleWeightOptions neg;
    neg.regularization = -1;
    CHECK_THROWS_WITH(gkc::lle_weights(pts, 3, neg), Catch::Contains("regularization"));
    const auto w = gkc::lle_weights(pts, 3);
    CHECK_THROWS_WITH(gkc::lle_energy(Eigen::MatrixXd::Zero(9, 2), w), Catch::Contains("N = 10"));
    Eigen::MatrixXd j(10, 3);
    CHECK_THROWS_WITH(gkc::lle_energy(Eigen::MatrixXd::Zero(10, 2), w, j), Catch::Contains("J_energy_X"));
    CHECK_THROWS_WITH(gkc::lle_energy_patch(Eigen::MatrixXd::Zero(10, 2), w, gkc::CentreIndices::Constant(1, 10)),
                      Catch::Contains("centre 0"));
    CHECK_THROWS_WITH(gkc::lle_embedding(w, 9), Catch::Contains("d = 9"));
  }
}
