// The real Kinect v1 frame (PCL's five_people.pcd): LZF and uncompressed copies agree exactly.
#include <catch2/catch.hpp>

#include <gkc/io/pcd.hpp>
#include <gkc/pointcloud/depth_image.hpp>

#include "depth_io_test_files.hpp"
#include "testing/data.hpp"

TEST_CASE("five_people.pcd: binary_compressed (LZF) and binary copies give identical values", "[io][pcd][data]") {
  // (GKC_REQUIRE_DATA_FILE's first argument must be spelled `path`: the macro also substitutes
  // the `path` in std::filesystem::path.)
  GKC_REQUIRE_DATA_FILE(path, "depth/pcl_five_people/five_people.pcd");
  const std::filesystem::path lzf_path = path;
  const std::filesystem::path bin_path = lzf_path.parent_path() / "five_people_binary_uncompressed.pcd";
  REQUIRE(std::filesystem::exists(bin_path));
#ifndef GKC_HAVE_LZF
  CHECK_THROWS_WITH(gkc::read_pcd<float>(lzf_path.string()), Catch::Contains("needs LZF support"));
#else
  const auto a = gkc::read_pcd<float>(lzf_path.string(), true);
  const auto b = gkc::read_pcd<float>(bin_path.string(), true);
  REQUIRE(a.width == 640);
  REQUIRE(a.height == 480);
  REQUIRE(b.width == 640);
  REQUIRE(b.height == 480);
  CHECK(gkc_test::bit_equal(a.points, b.points));  // NaNs in the same places, same bits
  // NOTES.txt: 239075 of 307200 points are finite.
  CHECK(gkc::count_non_finite(a.points) == 307200 - 239075);
  const auto finite = gkc::read_pcd<float>(lzf_path.string());
  CHECK(finite.size() == 239075);
  CHECK(finite.skipped_invalid == 307200 - 239075);

  // The organised cloud is the back-projection of its own z with the Kinect v1 intrinsics the
  // notes give (fx = fy = 525, cx = 319.5, cy = 239.5): pixel (u, v) holds column v·640 + u.
  const auto k = gkc::kinect_v1_intrinsics<double>();
  double worst = 0;
  Eigen::Index checked = 0;
  for (Eigen::Index v = 0; v < 480; v += 7)
    for (Eigen::Index u = 0; u < 640; u += 5) {
      const Eigen::Vector3f p = a.points.col(v * 640 + u);
      if (!p.allFinite()) continue;
      const Eigen::Vector3d q = gkc::back_project(k, double(u), double(v), double(p.z()));
      worst = std::max(worst, (q - p.cast<double>()).norm());
      ++checked;
    }
  CHECK(checked > 3000);
  CHECK(worst < 2e-3);  // metres; float storage and the camera's rounding
  // Kinect range: depths of finite points within 0.4-10 m.
  CHECK(finite.points.row(2).minCoeff() > 0.4f);
  CHECK(finite.points.row(2).maxCoeff() < 10.f);
#endif
}
