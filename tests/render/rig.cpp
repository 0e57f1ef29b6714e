#include <gkc/render/rig.hpp>

#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <set>

using namespace gkc::render;

namespace {

RigPose random_pose(const BodyRig& rig, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0, 0.7);
  RigPose p = rest_pose(rig);
  for (int j = 0; j < rig.size(); ++j) p.rotations.col(j) = Eigen::Vector3d(n(rng), n(rng), n(rng));
  p.root_position += Eigen::Vector3d(n(rng), n(rng), n(rng));
  return p;
}

}  // namespace

TEST_CASE("render rig: the adult body has the documented joints and anthropometry", "[render][rig]") {
  const BodyRig rig = adult_body_rig();
  REQUIRE_NOTHROW(rig.validate());
  REQUIRE(rig.size() == 21);
  const char* names[] = {"pelvis",         "spine",       "neck",          "head",        "head_top",
                         "left_shoulder",  "left_elbow",  "left_wrist",    "left_hand_tip", "right_shoulder",
                         "right_elbow",    "right_wrist", "right_hand_tip", "left_hip",   "left_knee",
                         "left_ankle",     "left_toe",    "right_hip",     "right_knee",  "right_ankle",
                         "right_toe"};
  for (int j = 0; j < 21; ++j) CHECK(rig.names[j] == names[j]);
  const Eigen::Matrix3Xd p = joint_positions(rig, rest_pose(rig));
  CHECK(p(1, rig.index("head_top")) == Approx(1.75));                 // stature
  CHECK(p(1, rig.index("left_shoulder")) == Approx(1.43));
  CHECK(p(0, rig.index("left_shoulder")) > 0);                         // left side is +x
  CHECK(p(1, rig.index("left_hip")) == Approx(0.93));
  CHECK(rig.bone_length(rig.index("left_knee")) == Approx(0.43));      // thigh
  CHECK(rig.bone_length(rig.index("left_ankle")) == Approx(0.42));     // shank
  CHECK(rig.bone_length(rig.index("left_elbow")) == Approx(0.30));     // upper arm
  CHECK(p(2, rig.index("left_toe")) > p(2, rig.index("left_ankle")));  // feet point to +z
  // Arm span (fingertip to fingertip) of adults is 1.00–1.07 × stature.
  const double span = p(0, rig.index("left_hand_tip")) - p(0, rig.index("right_hand_tip"));
  CHECK(span >= 1.75);
  CHECK(span <= 1.07 * 1.75);
  RigFrames f;
  forward_kinematics(rig, rest_pose(rig), f);
  CHECK(std::abs(lowest_surface_height(rig, f)) < 1e-12);  // soles on the floor
  // Scaling: a 1.5 m person is the 1.75 m one scaled about the world origin.
  const Eigen::Matrix3Xd q = joint_positions(adult_body_rig(1.5), rest_pose(adult_body_rig(1.5)));
  CHECK((q - (1.5 / 1.75) * p).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("render rig: the hand has the documented joints", "[render][rig]") {
  const BodyRig rig = adult_hand_rig();
  REQUIRE_NOTHROW(rig.validate());
  REQUIRE(rig.size() == 21);
  CHECK(rig.kind == RigKind::hand);
  std::set<std::string> names(rig.names.begin(), rig.names.end());
  for (const char* f : {"index", "middle", "ring", "little"})
    for (const char* j : {"_mcp", "_pip", "_dip", "_tip"}) CHECK(names.count(std::string(f) + j) == 1);
  for (const char* j : {"wrist", "thumb_cmc", "thumb_mcp", "thumb_ip", "thumb_tip"}) CHECK(names.count(j) == 1);
  const Eigen::Matrix3Xd p = joint_positions(rig, rest_pose(rig));
  CHECK(p.col(rig.index("middle_tip")).norm() == Approx(0.201).margin(0.015));  // hand length ≈ 0.19–0.2 m
  CHECK(p(0, rig.index("thumb_tip")) > p(0, rig.index("index_tip")));          // thumb towards +x
  // Flexing the index MCP by 90° about x swings the finger towards the palm side (+z).
  RigPose pose = rest_pose(rig);
  pose.rotations.col(rig.index("index_mcp")) = Eigen::Vector3d(M_PI / 2, 0, 0);
  const Eigen::Matrix3Xd q = joint_positions(rig, pose);
  const Eigen::Vector3d mcp = q.col(rig.index("index_mcp"));
  CHECK((q.col(rig.index("index_pip")) - mcp - Eigen::Vector3d(0, 0, 0.045)).norm() < 1e-12);
}

TEST_CASE("render rig: forward kinematics against hand-computed chains", "[render][rig]") {
  const BodyRig rig = adult_body_rig();
  RigPose pose = rest_pose(rig);
  // Elbow flexed 90° about −y (left arm, palm down): the forearm turns from +x to +z.
  pose.rotations.col(rig.index("left_elbow")) = Eigen::Vector3d(0, -M_PI / 2, 0);
  Eigen::Matrix3Xd p = joint_positions(rig, pose);
  const Eigen::Vector3d elbow = p.col(rig.index("left_elbow"));
  CHECK((p.col(rig.index("left_wrist")) - elbow - Eigen::Vector3d(0, 0, 0.25)).norm() < 1e-12);
  CHECK((p.col(rig.index("left_hand_tip")) - elbow - Eigen::Vector3d(0, 0, 0.43)).norm() < 1e-12);
  // The parent's rotation carries the child's: shoulder abducted −90° about z (arm down) and the
  // same elbow flexion now bends the forearm forward too, hanging from the shoulder.
  pose.rotations.col(rig.index("left_shoulder")) = Eigen::Vector3d(0, 0, -M_PI / 2);
  p = joint_positions(rig, pose);
  const Eigen::Vector3d shoulder = p.col(rig.index("left_shoulder"));
  CHECK((p.col(rig.index("left_elbow")) - shoulder - Eigen::Vector3d(0, -0.30, 0)).norm() < 1e-12);
  CHECK((p.col(rig.index("left_wrist")) - shoulder - Eigen::Vector3d(0, -0.30, 0.25)).norm() < 1e-12);
  // World frames compose the local rotations down the chain (eq. 6.1).
  RigFrames f;
  forward_kinematics(rig, pose, f);
  const int s = rig.index("left_shoulder"), e = rig.index("left_elbow");
  CHECK((f.rotation(e) - f.rotation(s) * local_rotation(pose, e).toRotationMatrix()).norm() < 1e-12);
  CHECK((local_rotation(pose, e).toRotationMatrix() -
         Eigen::AngleAxisd(M_PI / 2, -Eigen::Vector3d::UnitY()).toRotationMatrix()).norm() < 1e-12);
}

TEST_CASE("render rig: bone lengths and rigid motions are preserved by any pose", "[render][rig]") {
  std::mt19937_64 rng(4);
  for (const BodyRig& rig : {adult_body_rig(), adult_hand_rig()}) {
    for (int trial = 0; trial < 20; ++trial) {
      RigPose pose = random_pose(rig, rng);
      const Eigen::Matrix3Xd p = joint_positions(rig, pose);
      for (int j = 1; j < rig.size(); ++j)
        REQUIRE((p.col(j) - p.col(rig.parents[j])).norm() == Approx(rig.bone_length(j)).epsilon(1e-12));
      // Pre-rotating the root by R about its position and translating by t maps every joint by
      // x ↦ R (x − root) + root + t.
      const Eigen::AngleAxisd extra(0.8, Eigen::Vector3d(1, 2, -1).normalized());
      const Eigen::Vector3d t(0.3, -0.2, 0.5);
      RigPose moved = pose;
      const Eigen::Vector3d w0 = pose.rotations.col(0);
      const Eigen::Matrix3d r0 = w0.norm() > 0 ? Eigen::AngleAxisd(w0.norm(), w0.normalized()).toRotationMatrix()
                                               : Eigen::Matrix3d::Identity();
      const Eigen::AngleAxisd composed(extra.toRotationMatrix() * r0);
      moved.rotations.col(0) = composed.angle() * composed.axis();
      moved.root_position += t;
      const Eigen::Matrix3Xd q = joint_positions(rig, moved);
      const Eigen::Matrix3Xd expected =
          (extra.toRotationMatrix() * (p.colwise() - pose.root_position)).colwise() + (pose.root_position + t);
      REQUIRE((q - expected).cwiseAbs().maxCoeff() < 1e-12);
    }
  }
}

TEST_CASE("render rig: posed surfaces follow their joints and the lowest point is exact", "[render][rig]") {
  BodyRig rig;
  rig.names = {"root", "child"};
  rig.parents = {-1, 0};
  rig.offsets.resize(3, 2);
  rig.offsets << 0, 0, 1, 0, 0, 0;
  rig.offsets.col(0) = Eigen::Vector3d(0, 2, 0);
  rig.offsets.col(1) = Eigen::Vector3d(1, 0, 0);
  rig.ellipsoids.push_back({1, Eigen::Vector3d(0.5, 0, 0), Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.5, 0.1, 0.2)});
  rig.capsules.push_back({0, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, -0.5, 0), 0.1});
  REQUIRE_NOTHROW(rig.validate());
  RigPose pose = rest_pose(rig);
  RigFrames f;
  forward_kinematics(rig, pose, f);
  CHECK(lowest_surface_height(rig, f) == Approx(2 - 0.6));  // capsule bottom
  // Child rotated −90° about z: the ellipsoid (long axis 0.5 along the bone) hangs down from
  // (1, 2, 0) with its centre at (1, 1.5, 0) and its lowest point at y = 1.
  pose.rotations.col(1) = Eigen::Vector3d(0, 0, -M_PI / 2);
  forward_kinematics(rig, pose, f);
  CHECK(lowest_surface_height(rig, f) == Approx(1.0).epsilon(1e-12));
  gkc::render::Scene scene;
  pose_rig_surfaces(rig, f, scene);
  REQUIRE(scene.ellipsoids.size() == 1);
  CHECK((scene.ellipsoids.centres.col(0) - Eigen::Vector3d(1, 1.5, 0)).norm() < 1e-12);
  CHECK((scene.capsules.b.col(0) - Eigen::Vector3d(0, 1.5, 0)).norm() < 1e-12);
}

TEST_CASE("render rig: malformed rigs and poses throw", "[render][rig]") {
  BodyRig good = adult_body_rig();
  auto bad = [&](auto edit, const char* what) {
    BodyRig r = good;
    edit(r);
    CHECK_THROWS_WITH(r.validate(), Catch::Contains(what));
  };
  bad([](BodyRig& r) { r.names[3] = "spine"; }, "used twice");
  bad([](BodyRig& r) { r.parents[4] = 7; }, "parent");
  bad([](BodyRig& r) { r.parents[0] = 0; }, "root");
  bad([](BodyRig& r) { r.parents.pop_back(); }, "sizes");
  bad([](BodyRig& r) { r.offsets(1, 2) = std::nan(""); }, "offset");
  bad([](BodyRig& r) { r.capsules[0].radius = 0; }, "capsule 0");
  bad([](BodyRig& r) { r.ellipsoids[1].joint = 99; }, "ellipsoid 1");
  CHECK_THROWS_WITH(good.index("tail"), Catch::Contains("tail"));
  RigPose p = rest_pose(good);
  p.rotations.conservativeResize(3, 5);
  RigFrames f;
  CHECK_THROWS_AS(forward_kinematics(good, p, f), std::invalid_argument);
  CHECK_THROWS_AS(adult_body_rig(0.2), std::invalid_argument);
  CHECK_THROWS_AS(adult_hand_rig(-1), std::invalid_argument);
}
