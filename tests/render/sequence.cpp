#include <gkc/render/sequence.hpp>

#include <catch2/catch.hpp>
#include <cmath>

using namespace gkc::render;

TEST_CASE("render sequence: frames at the three camera resolutions with joints per frame", "[render][sequence]") {
  for (const Intrinsics& k : {smmc10_tof_intrinsics(), qvga_intrinsics(), kinect_v2_intrinsics()}) {
    const DepthSequence s = make_depth_sequence(MotionKind::walk, 3, 1, k);
    REQUIRE(s.size() == 3);
    REQUIRE(s.joints.size() == 3);
    CHECK(s.joint_names.size() == 21);
    CHECK(s.joint_parents.size() == 21);
    for (const DepthImage& d : s.frames) {
      CHECK(d.rows() == k.height);
      CHECK(d.cols() == k.width);
      // Body + floor + wall fill most pixels; the rest are noise dropouts or above the wall.
      CHECK((d.array() > 0).count() > 0.8 * d.size());
    }
  }
}

TEST_CASE("render sequence: ground-truth joints lie behind the rendered surface at their pixels",
          "[render][sequence]") {
  for (MotionKind kind : all_motion_kinds()) {
    INFO(motion_name(kind));
    const Motion m = procedural_motion(kind, 20, 3);
    SequenceOptions o = default_sequence_options(m.rig.kind, qvga_intrinsics());
    o.noise = NoiseModel::none();
    const DepthSequence s = render_sequence(m, o);
    for (int f = 0; f < s.size(); f += 4) {
      const Eigen::Matrix3Xd cam = s.joints_in_camera(f);
      for (int j = 0; j < m.rig.size(); ++j) {
        if (gkc::render::internal::is_end_site(m.rig.names[j])) continue;  // tips are on, not in, the surface
        REQUIRE((cam.col(j) - s.camera.to_camera(s.joints[f].col(j))).norm() < 1e-12);
        const Eigen::Vector2d uv = s.camera.project(cam.col(j));
        const int u = static_cast<int>(std::lround(uv.x())), v = static_cast<int>(std::lround(uv.y()));
        REQUIRE(u >= 0);
        REQUIRE(v >= 0);
        REQUIRE(u < s.camera.intrinsics.width);
        REQUIRE(v < s.camera.intrinsics.height);
        // Each joint is inside a solid capsule or ellipsoid, so the ray through its pixel meets a
        // surface in front of it — not more than a body thickness in front, unless occluded.
        const double z = s.frames[f](v, u) / 1000.0;
        INFO(m.rig.names[j] << " frame " << f << " joint depth " << cam(2, j) << " surface " << z);
        REQUIRE(z > 0);
        REQUIRE(z < cam(2, j) + 0.0006);  // + half a millimetre of rounding
      }
      // The pelvis, facing the camera, is seen directly: its surface is < 0.2 m in front of it.
      if (m.rig.kind == RigKind::body && kind != MotionKind::turn) {
        const Eigen::Vector2d uv = s.camera.project(cam.col(0));
        const double z = s.frames[f](std::lround(uv.y()), std::lround(uv.x())) / 1000.0;
        CHECK(cam(2, 0) - z < 0.2);
      }
    }
  }
}

TEST_CASE("render sequence: reproducible, and the noise seed changes only the noise", "[render][sequence]") {
  const Motion m = procedural_motion(MotionKind::kick, 6, 4);
  SequenceOptions o;
  const DepthSequence a = render_sequence(m, o), b = render_sequence(m, o);
  o.noise_seed = 2;
  const DepthSequence c = render_sequence(m, o);
  for (int f = 0; f < 6; ++f) {
    CHECK(a.frames[f] == b.frames[f]);
    CHECK(a.frames[f] != c.frames[f]);
    CHECK(a.joints[f] == c.joints[f]);
    // Most pixels agree to within a few noise σ (≤ 9.5 mm at 4 m plus quantisation).
    const auto both = (a.frames[f].array() > 0) && (c.frames[f].array() > 0);
    const auto diff = (a.frames[f].cast<int>() - c.frames[f].cast<int>()).array().abs();
    CHECK((both && diff < 100).count() > 0.95 * both.count());
  }
}

TEST_CASE("render sequence: the hand scene has no floor and a wall behind the hand", "[render][sequence]") {
  const DepthSequence s = make_depth_sequence(MotionKind::grasp, 2, 1);
  const DepthImage& d = s.frames[0];
  // Corners see the wall 0.85 m from the camera (0.35 m behind the hand) — or noise.
  int wall = 0;
  for (int v : {0, 143})
    for (int u : {0, 175}) wall += std::abs(d(v, u) - 850) < 30;
  CHECK(wall >= 3);
  const Eigen::Vector2d uv = s.camera.project(s.joints_in_camera(0).col(0) + Eigen::Vector3d(0, -0.05, 0));
  CHECK(s.frames[0](std::lround(uv.y()), std::lround(uv.x())) < 600);  // the palm, 0.5 m away
}

TEST_CASE("render sequence: bad options throw", "[render][sequence]") {
  const Motion m = procedural_motion(MotionKind::walk, 2, 1);
  SequenceOptions o;
  o.noise.outlier_probability = 2;
  CHECK_THROWS_WITH(render_sequence(m, o), Catch::Contains("outlier_probability"));
  o = SequenceOptions{};
  o.scene.back_wall_z_m = INFINITY;
  CHECK_THROWS_WITH(render_sequence(m, o), Catch::Contains("back_wall_z_m"));
  o = SequenceOptions{};
  o.camera.intrinsics.fx = 0;
  CHECK_THROWS_WITH(render_sequence(m, o), Catch::Contains("fx"));
  Motion empty = m;
  empty.poses.clear();
  empty.joint_positions.clear();
  CHECK_THROWS_WITH(render_sequence(empty, SequenceOptions{}), Catch::Contains("no frames"));
}
