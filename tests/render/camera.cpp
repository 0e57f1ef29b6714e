#include <gkc/render/camera.hpp>

#include <catch2/catch.hpp>
#include <cmath>

using namespace gkc::render;

TEST_CASE("render camera: presets have the documented resolutions and fields of view", "[render][camera]") {
  const Intrinsics tof = smmc10_tof_intrinsics(), qvga = qvga_intrinsics(), k2 = kinect_v2_intrinsics();
  CHECK(tof.width == 176);
  CHECK(tof.height == 144);
  CHECK(qvga.width == 320);
  CHECK(qvga.height == 240);
  CHECK(k2.width == 512);
  CHECK(k2.height == 424);
  for (const Intrinsics& k : {tof, qvga, k2}) CHECK_NOTHROW(k.validate());
  // Horizontal FOV 2·atan(w / 2f): SR4000 ≈ 43.5°, Kinect v2 ≈ 70°.
  CHECK(2 * std::atan(0.5 * tof.width / tof.fx) * 180 / M_PI == Approx(43.1).margin(1.0));
  CHECK(2 * std::atan(0.5 * k2.width / k2.fx) * 180 / M_PI == Approx(70.0).margin(1.0));
  const Intrinsics f = intrinsics_from_fov(320, 240, 60.0);
  CHECK(f.fx == Approx(160.0 / std::tan(M_PI / 6)));
  CHECK(f.cx == 159.5);
  CHECK(f.cy == 119.5);
}

TEST_CASE("render camera: projection inverts back-projection of hand-computed pixels", "[render][camera]") {
  const Intrinsics k{100, 80, 120.0, 110.0, 49.0, 41.0};
  // Pixel (u, v) = (79, 11) at depth 2 m: X = (79 − 49)·2/120 = 0.5, Y = (11 − 41)·2/110 = −6/11.
  const Eigen::Vector3d p = 2.0 * k.ray(79, 11);
  CHECK(p.x() == Approx(0.5));
  CHECK(p.y() == Approx(-6.0 / 11.0));
  CHECK(p.z() == 2.0);
  Camera cam;
  cam.intrinsics = k;
  const Eigen::Vector2d uv = cam.project(p);
  CHECK(uv.x() == Approx(79));
  CHECK(uv.y() == Approx(11));
}

TEST_CASE("render camera: look_at is a rigid motion that centres the target", "[render][camera]") {
  const Camera cam = look_at(qvga_intrinsics(), {0.3, 1.2, 4.0}, {-0.2, 0.8, 0.1});
  REQUIRE_NOTHROW(cam.validate());
  const Eigen::Vector3d t = cam.to_camera({-0.2, 0.8, 0.1});
  CHECK(std::abs(t.x()) < 1e-12);
  CHECK(std::abs(t.y()) < 1e-12);
  CHECK(t.z() == Approx((Eigen::Vector3d(0.3, 1.2, 4.0) - Eigen::Vector3d(-0.2, 0.8, 0.1)).norm()));
  // A point above the target appears higher in the image (smaller v); one to the world's +x
  // (seen from +z looking towards −z) appears to the right.
  CHECK(cam.project(cam.to_camera({-0.2, 1.3, 0.1})).y() < qvga_intrinsics().cy);
  CHECK(cam.project(cam.to_camera({0.3, 0.8, 0.1})).x() > qvga_intrinsics().cx);
  const Eigen::Vector3d w(0.1, -0.4, 2.5);
  CHECK((cam.world_from_camera * cam.to_camera(w) - w).norm() < 1e-12);
}

TEST_CASE("render camera: bad intrinsics and poses throw naming the field", "[render][camera]") {
  Intrinsics k;
  k.width = 0;
  CHECK_THROWS_WITH(k.validate(), Catch::Contains("width"));
  k = Intrinsics{};
  k.fy = -1;
  CHECK_THROWS_WITH(k.validate(), Catch::Contains("fy"));
  k = Intrinsics{};
  k.cy = std::nan("");
  CHECK_THROWS_WITH(k.validate(), Catch::Contains("cy"));
  CHECK_THROWS_AS(intrinsics_from_fov(100, 100, 180), std::invalid_argument);
  CHECK_THROWS_AS(look_at(Intrinsics{}, {1, 2, 3}, {1, 2, 3}), std::invalid_argument);
  CHECK_THROWS_WITH(look_at(Intrinsics{}, {0, 0, 0}, {0, 5, 0}), Catch::Contains("parallel"));
  Camera cam;
  cam.world_from_camera.linear() *= 1.01;
  CHECK_THROWS_WITH(cam.validate(), Catch::Contains("rotation"));
  cam.world_from_camera.linear() = -Eigen::Matrix3d::Identity();
  CHECK_THROWS_AS(cam.validate(), std::invalid_argument);
}
