// Tests of gkc/pointcloud/octree.hpp against a brute-force recursive reference of §7.2.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <gkc/pointcloud/octree.hpp>
#include <limits>
#include <map>
#include <vector>

#include "octree_reference.hpp"
#include "scene.hpp"

TEMPLATE_TEST_CASE("octree_partition matches a brute-force recursion of §7.2", "[pointcloud][octree]", float,
                   double) {
  using Scalar = TestType;
  const auto pts = gkc_test::synthetic_scene<Scalar>(6000);
  for (int min_points : {1, 5}) {
    gkc::OctreeOptions<Scalar> opt;
    opt.min_points = min_points;
    const auto res = gkc::octree_partition(pts, opt, true);
    gkc_test::check_against_reference(pts, opt, res, std::is_same_v<Scalar, float> ? 1e-6 : 1e-12);
    CHECK(res.used_points() + res.dropped_points == pts.cols());
    res.gaussians.validate();
  }
}

TEMPLATE_TEST_CASE("octree leaves satisfy the split rule and their cubes contain their points", "[pointcloud][octree]",
                   float, double) {
  using Scalar = TestType;
  const auto pts = gkc_test::synthetic_scene<Scalar>(4000, 11);
  gkc::OctreeOptions<Scalar> opt;
  opt.min_points = 1;
  const auto res = gkc::octree_partition(pts, opt, true);
  REQUIRE(res.size() > 20);
  const double side0 = double(res.root.side);
  std::vector<double> s1(std::size_t(res.size()), 0), s2(std::size_t(res.size()), 0);
  std::vector<std::array<long, 3>> cell(std::size_t(res.size()), {-1, -1, -1});
  for (Eigen::Index i = 0; i < pts.cols(); ++i) {
    const int j = res.point_leaf[i];
    REQUIRE(j >= 0);
    const double z = double(pts(2, i));
    s1[std::size_t(j)] += z;
    s2[std::size_t(j)] += z * z;
    // All points of a leaf lie in one cube of the leaf's level.
    const double sl = side0 / double(1 << res.levels[j]);
    std::array<long, 3> c;
    for (int a = 0; a < 3; ++a)
      c[std::size_t(a)] = std::min(long((double(pts(a, i)) - double(res.root.origin[a])) / sl), (1L << res.levels[j]) - 1);
    if (cell[std::size_t(j)][0] < 0) cell[std::size_t(j)] = c;
    CHECK(cell[std::size_t(j)] == c);
  }
  int deepest = 0;
  for (Eigen::Index j = 0; j < res.size(); ++j) {
    const double n = res.point_counts[j];
    const double var = s2[std::size_t(j)] / n - (s1[std::size_t(j)] / n) * (s1[std::size_t(j)] / n);
    // Unsplit leaves are flat enough along depth, unless they reached n_level.
    if (res.levels[j] < opt.max_level) CHECK(var <= double(opt.eta_depth) * double(opt.eta_depth) * (1 + 1e-6) + 1e-12);
    deepest = std::max(deepest, int(res.levels[j]));
  }
  CHECK(deepest == opt.max_level);  // the blobs' curved fronts reach n_level
}

TEMPLATE_TEST_CASE("octree special clouds", "[pointcloud][octree]", float, double) {
  using Scalar = TestType;
  gkc::OctreeOptions<Scalar> opt;
  SECTION("empty cloud gives an empty SoG") {
    const auto res = gkc::octree_partition(gkc::Points3<Scalar>(3, 0), opt);
    CHECK(res.size() == 0);
    CHECK(res.input_points == 0);
  }
  SECTION("a fronto-parallel plane is one leaf at the root") {
    gkc::Points3<Scalar> p(3, 100);
    for (int i = 0; i < 100; ++i) p.col(i) << Scalar(i % 10) * Scalar(0.1), Scalar(i / 10) * Scalar(0.05), Scalar(2);
    const auto res = gkc::octree_partition(p, opt);
    REQUIRE(res.size() == 1);
    CHECK(res.levels[0] == 0);
    CHECK(res.point_counts[0] == 100);
    CHECK(double(res.root.side) == Approx(0.9));
    CHECK(double(res.gaussians.variances[0]) == Approx(0.45 * 0.45));
    CHECK(double(res.gaussians.means(0, 0)) == Approx(0.45));
    CHECK(double(res.gaussians.means(1, 0)) == Approx(0.225));
    CHECK(double(res.gaussians.means(2, 0)) == Approx(2.0));
  }
  SECTION("a single point: root side min_root_side") {
    gkc::Points3<Scalar> p(3, 1);
    p << 1, 2, 3;
    opt.min_points = 1;
    const auto res = gkc::octree_partition(p, opt);
    REQUIRE(res.size() == 1);
    CHECK(double(res.gaussians.variances[0]) == Approx(0.25e-6));
    CHECK(res.gaussians.means.col(0) == p.col(0));
  }
  SECTION("non-finite points are skipped and counted; the rest is partitioned as without them") {
    const auto clean = gkc_test::synthetic_scene<Scalar>(1000, 3);
    gkc::Points3<Scalar> dirty(3, 1003);
    dirty.leftCols(500) = clean.leftCols(500);
    dirty.col(500) << std::numeric_limits<Scalar>::quiet_NaN(), 0, 1;
    dirty.col(501) << 0, std::numeric_limits<Scalar>::infinity(), 1;
    dirty.col(502) << 0, 1, -std::numeric_limits<Scalar>::infinity();
    dirty.rightCols(500) = clean.rightCols(500);
    const auto a = gkc::octree_partition(clean, opt);
    const auto b = gkc::octree_partition(dirty, opt);
    CHECK(b.skipped_invalid == 3);
    CHECK(b.input_points == 1003);
    REQUIRE(a.size() == b.size());
    CHECK(a.gaussians.means == b.gaussians.means);
    CHECK((a.point_counts == b.point_counts).all());
  }
  SECTION("only non-finite points") {
    gkc::Points3<Scalar> p = gkc::Points3<Scalar>::Constant(3, 4, std::numeric_limits<Scalar>::quiet_NaN());
    const auto res = gkc::octree_partition(p, opt);
    CHECK(res.size() == 0);
    CHECK(res.skipped_invalid == 4);
  }
  SECTION("eta_depth = 0 splits every non-flat node down to n_level") {
    const auto p = gkc_test::synthetic_scene<Scalar>(500, 5);
    opt.eta_depth = 0;
    opt.max_level = 3;
    opt.min_points = 1;
    const auto res = gkc::octree_partition(p, opt);
    for (Eigen::Index j = 0; j < res.size(); ++j)
      if (res.point_counts[j] > 1) CHECK((res.levels[j] == 3 || res.levels[j] == 0));
    CHECK(res.used_points() == 500);
  }
  SECTION("max_level 0 gives one Gaussian at the centroid") {
    const auto p = gkc_test::synthetic_scene<Scalar>(300, 9);
    opt.max_level = 0;
    const auto res = gkc::octree_partition(p, opt);
    REQUIRE(res.size() == 1);
    const Eigen::Vector3d c = p.template cast<double>().rowwise().mean();
    for (int a = 0; a < 3; ++a) CHECK(double(res.gaussians.means(a, 0)) == Approx(c[a]).epsilon(1e-6));
  }
  SECTION("a fixed root cube rejects and counts outside points") {
    const auto p = gkc_test::synthetic_scene<Scalar>(2000, 5);
    opt.root = gkc::OctreeCube<Scalar>{Eigen::Matrix<Scalar, 3, 1>(-2, -2, 0), Scalar(3)};  // z in [0, 3]: no wall
    const auto res = gkc::octree_partition(p, opt);
    Eigen::Index outside = 0;
    for (Eigen::Index i = 0; i < p.cols(); ++i)
      outside += (p.col(i).array() >= Scalar(-2)).all() && p(0, i) <= 1 && p(1, i) <= 1 && p(2, i) >= 0 &&
                         p(2, i) <= 3
                     ? 0
                     : 1;
    CHECK(res.outside_root == outside);
    CHECK(res.used_points() + res.dropped_points + outside == 2000);
    CHECK(res.root.side == Scalar(3));
  }
  SECTION("depth_direction: the same scene rotated about x with the direction rotated") {
    // With u = −z the depth statistics are the same (std is sign-invariant).
    const auto p = gkc_test::synthetic_scene<Scalar>(2000, 5);
    const auto a = gkc::octree_partition(p, opt);
    opt.depth_direction = -Eigen::Matrix<Scalar, 3, 1>::UnitZ();
    const auto b = gkc::octree_partition(p, opt);
    REQUIRE(a.size() == b.size());
    CHECK((a.levels == b.levels).all());
    // With u = x the split decisions differ.
    opt.depth_direction = Eigen::Matrix<Scalar, 3, 1>::UnitX();
    const auto c = gkc::octree_partition(p, opt);
    CHECK(c.size() != a.size());
  }
}

TEMPLATE_TEST_CASE("octree is translation equivariant and reuses its workspace", "[pointcloud][octree]", float, double) {
  using Scalar = TestType;
  const auto p = gkc_test::synthetic_scene<Scalar>(3000, 21);
  gkc::OctreeOptions<Scalar> opt;
  gkc::OctreeWorkspace<Scalar> ws;
  const auto a = gkc::octree_partition(p, opt, ws);
  gkc::Points3<Scalar> q = p;
  q.colwise() += Eigen::Matrix<Scalar, 3, 1>(Scalar(0.25), Scalar(-0.5), Scalar(1));
  const auto b = gkc::octree_partition(q, opt, ws);
  REQUIRE(a.size() == b.size());
  CHECK((a.levels == b.levels).all());
  CHECK((a.point_counts == b.point_counts).all());
  const double tol = std::is_same_v<Scalar, float> ? 1e-5 : 1e-12;
  CHECK(((b.gaussians.means.colwise() - Eigen::Matrix<Scalar, 3, 1>(Scalar(0.25), Scalar(-0.5), Scalar(1))) -
         a.gaussians.means)
            .cwiseAbs()
            .maxCoeff() <= tol);
  // Same workspace, first cloud again: identical result.
  const auto c = gkc::octree_partition(p, opt, ws);
  CHECK(c.gaussians.means == a.gaussians.means);
}

TEMPLATE_TEST_CASE("OctreeOptions::validate rejects bad options", "[pointcloud][octree]", float, double) {
  using Scalar = TestType;
  const gkc::Points3<Scalar> p = gkc_test::synthetic_scene<Scalar>(10);
  auto bad = [&](auto mutate) {
    gkc::OctreeOptions<Scalar> o;
    mutate(o);
    return o;
  };
  CHECK_THROWS_WITH(gkc::octree_partition(p, bad([](auto& o) { o.eta_depth = -1; })), Catch::Contains("eta_depth"));
  CHECK_THROWS_WITH(gkc::octree_partition(p, bad([](auto& o) { o.eta_depth = std::numeric_limits<Scalar>::quiet_NaN(); })),
                    Catch::Contains("eta_depth"));
  CHECK_THROWS_WITH(gkc::octree_partition(p, bad([](auto& o) { o.max_level = 11; })), Catch::Contains("max_level"));
  CHECK_THROWS_WITH(gkc::octree_partition(p, bad([](auto& o) { o.max_level = -1; })), Catch::Contains("max_level"));
  CHECK_THROWS_WITH(gkc::octree_partition(p, bad([](auto& o) { o.min_points = 0; })), Catch::Contains("min_points"));
  CHECK_THROWS_WITH(gkc::octree_partition(p, bad([](auto& o) { o.depth_direction *= 2; })),
                    Catch::Contains("depth_direction"));
  CHECK_THROWS_WITH(gkc::octree_partition(p, bad([](auto& o) { o.min_root_side = 0; })),
                    Catch::Contains("min_root_side"));
  CHECK_THROWS_WITH(gkc::octree_partition(p, bad([](auto& o) {
                      o.root = gkc::OctreeCube<Scalar>{Eigen::Matrix<Scalar, 3, 1>::Zero(), Scalar(0)};
                    })),
                    Catch::Contains("root"));
}
