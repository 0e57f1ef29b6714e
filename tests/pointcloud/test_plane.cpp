// RANSAC floor fit and floor removal on synthetic scenes with known planes.
#include <catch2/catch.hpp>

#include <cmath>
#include <gkc/pointcloud/plane.hpp>
#include <random>

#include "scene.hpp"

TEMPLATE_TEST_CASE("fit_floor_plane recovers the floor, not the larger wall", "[pointcloud][plane]", float, double) {
  using Scalar = TestType;
  // The scene's wall (40% of points, z = 3.5) outnumbers its floor (20%, y = 1.2): the tilt
  // constraint around up = −y must pick the floor.
  const auto p = gkc_test::synthetic_scene<Scalar>(20000, 4);
  gkc::FloorOptions<Scalar> opt;
  const auto fit = gkc::fit_floor_plane(p, opt);
  REQUIRE(fit.found);
  const Eigen::Vector3d n = fit.plane.normal.template cast<double>();
  CHECK(n.dot(Eigen::Vector3d(0, -1, 0)) > std::cos(0.5 * 3.14159 / 180));  // within 0.5°
  // The true floor (y = 1.2, z from 1 to 3.5 m) lies within 1 cm of the fitted plane: the
  // least-squares refinement also sees the bottom 3 cm of the wall at the far edge (z = 3.5) and
  // tilts by a few mm there, well inside the 3 cm removal band.
  for (double z : {1.0, 2.25, 3.5})
    for (double x : {-1.5, 1.5})
      CHECK(std::abs(double(fit.plane.signed_distance(Eigen::Matrix<Scalar, 3, 1>(Scalar(x), Scalar(1.2), Scalar(z))))) <
            0.01);
  CHECK(double(fit.inliers) / 20000 == Approx(0.2).margin(0.02));
  // Camera origin is above the floor.
  CHECK(double(fit.plane.signed_distance(Eigen::Matrix<Scalar, 3, 1>::Zero())) > 0);

  const auto kept = gkc::remove_below_plane(p, fit.plane, opt.distance_threshold);
  for (Eigen::Index i = 0; i < kept.cols(); ++i) CHECK(double(kept(1, i)) < 1.2 - 0.02);
  // Everything not on the floor survives (blobs end at y ≤ 1.1, the wall at y ≤ 1.2 − 3 cm or
  // lower parts are within the band).
  Eigen::Index expected = 0;
  for (Eigen::Index i = 0; i < p.cols(); ++i)
    expected += double(fit.plane.signed_distance(Eigen::Matrix<Scalar, 3, 1>(p.col(i)))) > double(opt.distance_threshold);
  CHECK(kept.cols() == expected);
}

TEMPLATE_TEST_CASE("fit_floor_plane: a tilted floor, no floor, bad input", "[pointcloud][plane]", float, double) {
  using Scalar = TestType;
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-2, 2);
  std::normal_distribution<double> noise(0, 0.005);
  // Floor tilted by 10° about x, 1.5 m below the camera, plus clutter.
  const double t = 10 * 3.14159265358979 / 180;
  const Eigen::Vector3d up(0, -std::cos(t), std::sin(t));
  gkc::Points3<Scalar> p(3, 3000);
  for (int i = 0; i < 3000; ++i) {
    Eigen::Vector3d q;
    if (i % 3 != 0) {
      const Eigen::Vector3d e1(1, 0, 0), e2 = up.cross(e1);
      q = -1.5 * up + u(rng) * e1 + (u(rng) + 3) * e2 + noise(rng) * up;
    } else {
      q = Eigen::Vector3d(u(rng), u(rng) * 0.5, 3 + u(rng) * 0.5);
    }
    p.col(i) = q.cast<Scalar>();
  }
  const auto fit = gkc::fit_floor_plane(p);
  REQUIRE(fit.found);
  CHECK(fit.plane.normal.template cast<double>().dot(up) > std::cos(1 * 3.14159 / 180));
  CHECK(double(fit.plane.offset) == Approx(1.5).margin(0.01));
  // Reproducible from the seed.
  const auto again = gkc::fit_floor_plane(p);
  CHECK(again.plane.normal == fit.plane.normal);

  // Only a vertical wall: no floor within 30° of up.
  gkc::Points3<Scalar> wall(3, 500);
  for (int i = 0; i < 500; ++i) wall.col(i) << Scalar(u(rng)), Scalar(u(rng)), Scalar(3 + noise(rng));
  const auto none = gkc::fit_floor_plane(wall);
  CHECK_FALSE(none.found);
  CHECK_FALSE(gkc::fit_floor_plane(gkc::Points3<Scalar>(3, 2)).found);

  gkc::Points3<Scalar> bad = wall;
  bad(1, 7) = std::numeric_limits<Scalar>::quiet_NaN();
  CHECK_THROWS_WITH(gkc::fit_floor_plane(bad), Catch::Contains("point 7"));
  gkc::FloorOptions<Scalar> o;
  o.distance_threshold = 0;
  CHECK_THROWS_WITH(gkc::fit_floor_plane(wall, o), Catch::Contains("distance_threshold"));
  o = {};
  o.iterations = 0;
  CHECK_THROWS_WITH(gkc::fit_floor_plane(wall, o), Catch::Contains("iterations"));
  o = {};
  o.up.setZero();
  CHECK_THROWS_WITH(gkc::fit_floor_plane(wall, o), Catch::Contains("up"));
  o = {};
  o.max_tilt_deg = 95;
  CHECK_THROWS_WITH(gkc::fit_floor_plane(wall, o), Catch::Contains("max_tilt_deg"));
  CHECK_THROWS_AS(gkc::Plane<Scalar>::from_coefficients(0, 0, 0, 1), std::invalid_argument);
  const auto pc = gkc::Plane<Scalar>::from_coefficients(0, 2, 0, -2);
  CHECK(pc.normal == Eigen::Matrix<Scalar, 3, 1>(0, 1, 0));
  CHECK(pc.offset == Scalar(-1));
}
