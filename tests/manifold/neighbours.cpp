#include <catch2/catch.hpp>
#include <gkc/manifold/neighbours.hpp>

#include <algorithm>
#include <limits>
#include <numeric>
#include <vector>

#include "manifold/generators.hpp"

namespace {

// Brute-force reference: indices of the k nearest other rows of point i, sorted by (distance, index).
std::vector<Eigen::Index> brute_knn(const Eigen::MatrixXd& ref, const Eigen::VectorXd& q, Eigen::Index k, Eigen::Index skip) {
  std::vector<std::pair<double, Eigen::Index>> d;
  for (Eigen::Index j = 0; j < ref.rows(); ++j)
    if (j != skip) d.emplace_back((ref.row(j).transpose() - q).squaredNorm(), j);
  std::sort(d.begin(), d.end());
  std::vector<Eigen::Index> out;
  for (Eigen::Index a = 0; a < k; ++a) out.push_back(d[static_cast<std::size_t>(a)].second);
  return out;
}

}  // namespace

TEMPLATE_TEST_CASE("nearest_neighbours matches brute force in low and high dimension", "[manifold][knn]", float, double) {
  for (const Eigen::Index dim : {2, 3, 59}) {
    const Eigen::MatrixXd pts = gkc_test::gaussian_matrix(300, dim, 7u + static_cast<unsigned>(dim));
    const Eigen::Matrix<TestType, Eigen::Dynamic, Eigen::Dynamic> p = pts.cast<TestType>();
    const Eigen::Index k = 10;
    const gkc::NeighbourMatrix nb = gkc::nearest_neighbours(p, k);
    REQUIRE(nb.rows() == k);
    REQUIRE(nb.cols() == pts.rows());
    const Eigen::MatrixXd pd = p.template cast<double>();
    for (Eigen::Index i = 0; i < pts.rows(); ++i) {
      const auto ref = brute_knn(pd, pd.row(i).transpose(), k, i);
      for (Eigen::Index a = 0; a < k; ++a) {
        INFO("dim " << dim << " point " << i << " rank " << a);
        CHECK(nb(a, i) == ref[static_cast<std::size_t>(a)]);
      }
    }
  }
}

TEST_CASE("nearest_neighbours never lists the point itself, even among duplicates", "[manifold][knn]") {
  Eigen::MatrixXd pts = gkc_test::gaussian_matrix(20, 3, 3);
  for (int r = 1; r < 5; ++r) pts.row(r) = pts.row(0);  // five copies of one point
  const gkc::NeighbourMatrix nb = gkc::nearest_neighbours(pts, 3);
  for (Eigen::Index i = 0; i < pts.rows(); ++i)
    for (Eigen::Index a = 0; a < 3; ++a) CHECK(nb(a, i) != i);
  // Point 0's three nearest are three of its duplicates, ties broken by index.
  CHECK(nb(0, 0) == 1);
  CHECK(nb(1, 0) == 2);
  CHECK(nb(2, 0) == 3);
}

TEST_CASE("nearest_neighbours with separate queries matches brute force", "[manifold][knn]") {
  const Eigen::MatrixXd ref = gkc_test::gaussian_matrix(200, 5, 11);
  const Eigen::MatrixXd q = gkc_test::gaussian_matrix(40, 5, 12);
  const gkc::NeighbourMatrix nb = gkc::nearest_neighbours(q, ref, 7);
  for (Eigen::Index i = 0; i < q.rows(); ++i) {
    const auto b = brute_knn(ref, q.row(i).transpose(), 7, -1);
    for (Eigen::Index a = 0; a < 7; ++a) CHECK(nb(a, i) == b[static_cast<std::size_t>(a)]);
  }
  // Querying the reference itself without self-exclusion finds each point first.
  const gkc::NeighbourMatrix self = gkc::nearest_neighbours(ref, ref, 1);
  for (Eigen::Index i = 0; i < ref.rows(); ++i) CHECK(self(0, i) == i);
}

TEST_CASE("nearest_neighbours rejects bad input with clear messages", "[manifold][knn][errors]") {
  Eigen::MatrixXd pts = gkc_test::gaussian_matrix(6, 3, 1);
  CHECK_THROWS_WITH(gkc::nearest_neighbours(pts, 6), Catch::Contains("k = 6") && Catch::Contains("<= 5"));
  CHECK_THROWS_AS(gkc::nearest_neighbours(pts, 0), std::invalid_argument);
  CHECK_NOTHROW(gkc::nearest_neighbours(pts, 5));
  pts(4, 2) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(gkc::nearest_neighbours(pts, 2), Catch::Contains("point 4") && Catch::Contains("coordinate 2"));
  const Eigen::MatrixXd q = gkc_test::gaussian_matrix(3, 2, 1);
  CHECK_THROWS_WITH(gkc::nearest_neighbours(q, gkc_test::gaussian_matrix(6, 3, 1), 2), Catch::Contains("columns"));
  gkc::KnnOptions bad;
  bad.leaf_max_size = 0;
  CHECK_THROWS_WITH(gkc::nearest_neighbours(gkc_test::gaussian_matrix(6, 3, 1), 2, bad), Catch::Contains("leaf_max_size"));
}
