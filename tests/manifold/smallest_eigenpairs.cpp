#include <catch2/catch.hpp>
#include <gkc/manifold/smallest_eigenpairs.hpp>

#include <cmath>
#include <limits>
#include <vector>

namespace {

// Laplacian of the path graph 0 − 1 − … − (n−1): eigenvalues 2 − 2cos(πk/n), eigenvectors
// cos(πk(j + ½)/n), k = 0…n−1 (the DCT-II basis).
Eigen::SparseMatrix<double> path_laplacian(Eigen::Index n) {
  std::vector<Eigen::Triplet<double>> t;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double deg = (i == 0 || i == n - 1) ? 1.0 : 2.0;
    t.emplace_back(static_cast<int>(i), static_cast<int>(i), deg);
    if (i + 1 < n) {
      t.emplace_back(static_cast<int>(i), static_cast<int>(i + 1), -1.0);
      t.emplace_back(static_cast<int>(i + 1), static_cast<int>(i), -1.0);
    }
  }
  Eigen::SparseMatrix<double> m(n, n);
  m.setFromTriplets(t.begin(), t.end());
  return m;
}

}  // namespace

TEST_CASE("smallest_eigenpairs matches the closed-form spectrum of a path Laplacian", "[manifold][eigen]") {
  const Eigen::Index n = 500, count = 6;
  const double pi = 3.14159265358979323846;
  const Eigen::SparseMatrix<double> m = path_laplacian(n);
  for (const auto method : {gkc::EigenMethod::sparse, gkc::EigenMethod::dense}) {
    gkc::SmallestEigenOptions opt;
    opt.method = method;
    const gkc::SmallestEigenpairs r = gkc::smallest_eigenpairs(m, count, opt);
    REQUIRE(r.converged);
    CHECK(r.method == method);
    CHECK(r.max_residual <= 1e-10);
    for (Eigen::Index k = 0; k < count; ++k) {
      const double exact = 2.0 - 2.0 * std::cos(pi * static_cast<double>(k) / static_cast<double>(n));
      INFO("k = " << k);
      CHECK(std::abs(r.values(k) - exact) <= 1e-12 + 1e-8 * exact);
      Eigen::VectorXd v(n);
      for (Eigen::Index j = 0; j < n; ++j) v(j) = std::cos(pi * static_cast<double>(k) * (static_cast<double>(j) + 0.5) / static_cast<double>(n));
      v.normalize();
      CHECK(std::abs(v.dot(r.vectors.col(k))) == Approx(1.0).epsilon(1e-8));
    }
    CHECK((r.vectors.transpose() * r.vectors - Eigen::MatrixXd::Identity(count, count)).norm() < 1e-10);
  }
}

TEST_CASE("smallest_eigenpairs automatic method follows the dense/sparse crossover", "[manifold][eigen]") {
  gkc::SmallestEigenOptions opt;
  opt.dense_max_size = 100;
  CHECK(gkc::smallest_eigenpairs(path_laplacian(100), 3, opt).method == gkc::EigenMethod::dense);
  CHECK(gkc::smallest_eigenpairs(path_laplacian(101), 3, opt).method == gkc::EigenMethod::sparse);
  // A block as large as the matrix falls back to dense.
  opt.method = gkc::EigenMethod::sparse;
  CHECK(gkc::smallest_eigenpairs(path_laplacian(12), 3, opt).method == gkc::EigenMethod::dense);
}

TEST_CASE("smallest_eigenpairs reports non-convergence as status with the best iterate", "[manifold][eigen]") {
  gkc::SmallestEigenOptions opt;
  opt.method = gkc::EigenMethod::sparse;
  opt.max_iterations = 1;
  opt.extra_vectors = 0;
  const gkc::SmallestEigenpairs r = gkc::smallest_eigenpairs(path_laplacian(400), 4, opt);
  CHECK_FALSE(r.converged);
  CHECK(r.iterations == 1);
  CHECK(r.max_residual > opt.tolerance);
  CHECK(r.vectors.cols() == 4);
  CHECK(r.vectors.allFinite());
}

TEST_CASE("smallest_eigenpairs rejects bad input", "[manifold][eigen][errors]") {
  CHECK_THROWS_WITH(gkc::smallest_eigenpairs(Eigen::SparseMatrix<double>(3, 4), 1), Catch::Contains("square"));
  CHECK_THROWS_WITH(gkc::smallest_eigenpairs(path_laplacian(5), 6), Catch::Contains("count = 6"));
  CHECK_THROWS_WITH(gkc::smallest_eigenpairs(path_laplacian(5), 0), Catch::Contains("count = 0"));
  Eigen::SparseMatrix<double> nan = path_laplacian(5);
  nan.coeffRef(2, 2) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(gkc::smallest_eigenpairs(nan, 1), Catch::Contains("(2, 2)"));
  const Eigen::SparseMatrix<double> neg = -path_laplacian(400);
  gkc::SmallestEigenOptions sparse;
  sparse.method = gkc::EigenMethod::sparse;
  CHECK_THROWS_WITH(gkc::smallest_eigenpairs(neg, 2, sparse), Catch::Contains("positive semi-definite"));
  gkc::SmallestEigenOptions dense;
  dense.method = gkc::EigenMethod::dense;
  CHECK_THROWS_WITH(gkc::smallest_eigenpairs(neg, 2, dense), Catch::Contains("positive semi-definite"));
  gkc::SmallestEigenOptions bad;
  bad.tolerance = 0;
  CHECK_THROWS_WITH(gkc::smallest_eigenpairs(path_laplacian(5), 1, bad), Catch::Contains("tolerance"));
}
