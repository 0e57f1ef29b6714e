#include <catch2/catch.hpp>

#include <gkc/skeleton.hpp>

#include "skeleton/random_tree.hpp"

using gkc::JointKind;
using V3 = Eigen::Vector3d;

namespace {
const char* kArm = R"(# a little arm
root  pelvis     -          0 0 1.0
ball  shoulder_l pelvis     0.2 0 0.4
hinge elbow_l    shoulder_l 0.3 0 0     0 0 2   # axis is normalised
fixed hand_l     elbow_l    0.25 0 0
)";
}

TEST_CASE("skeleton from code: layout, offsets, rest positions", "[skeleton]") {
  gkc::Skeletond s;
  s.add_joint("pelvis", "", JointKind::root, V3(0, 0, 1));
  s.add_joint("shoulder_l", "pelvis", JointKind::ball, V3(0.2, 0, 0.4));
  s.add_joint("elbow_l", "shoulder_l", JointKind::hinge, V3(0.3, 0, 0), V3(0, 0, 2));
  s.add_joint("hand_l", "elbow_l", JointKind::fixed, V3(0.25, 0, 0));
  CHECK(s.size() == 4);
  CHECK(s.num_parameters() == 7 + 4 + 2);
  CHECK(s.parameter_offset(0) == 0);
  CHECK(s.parameter_offset(1) == 7);
  CHECK(s.parameter_offset(2) == 11);
  CHECK(s.parameter_offset(3) == 13);
  CHECK(s.depth() == 4);
  CHECK(s.index("elbow_l") == 2);
  CHECK(s.find("nope") == -1);
  CHECK((s.joint(2).axis - V3(0, 0, 1)).norm() == 0.0);
  CHECK((s.rest_position(3) - V3(0.75, 0, 1.4)).norm() < 1e-15);
  const gkc::Skeletonf f = s.cast<float>();
  CHECK(f.num_parameters() == s.num_parameters());
  CHECK(f.joint(3).name == "hand_l");
}

TEST_CASE("malformed trees are rejected, naming the joint", "[skeleton]") {
  using J = gkc::Joint<double>;
  CHECK_THROWS_WITH(gkc::Skeletond({J{"a", 0, JointKind::root, V3::Zero(), V3::UnitX()}}), Catch::Contains("must be the root"));
  CHECK_THROWS_WITH(gkc::Skeletond({J{"a", -1, JointKind::root}, J{"b", -1, JointKind::ball}}), Catch::Contains("second root"));
  CHECK_THROWS_WITH(gkc::Skeletond({J{"a", -1, JointKind::root}, J{"b", 2, JointKind::ball}, J{"c", 0, JointKind::ball}}),
                    Catch::Contains("parents before children"));
  CHECK_THROWS_WITH(gkc::Skeletond({J{"a", -1, JointKind::root}, J{"b", 1, JointKind::ball}}),
                    Catch::Contains("'b'") && Catch::Contains("earlier joint"));
  CHECK_THROWS_WITH(gkc::Skeletond({J{"a", -1, JointKind::root}, J{"a", 0, JointKind::ball}}), Catch::Contains("duplicate name"));
  CHECK_THROWS_WITH(gkc::Skeletond({J{"", -1, JointKind::root}}), Catch::Contains("empty name"));
  CHECK_THROWS_WITH(gkc::Skeletond({J{"a", -1, JointKind::root}, J{"b", 0, JointKind::root}}), Catch::Contains("only for joint 0"));
  CHECK_THROWS_WITH(gkc::Skeletond({J{"a", -1, JointKind::root}, J{"b", 0, JointKind::hinge, V3::Zero(), V3::Zero()}}),
                    Catch::Contains("hinge axis"));
  CHECK_THROWS_WITH(gkc::Skeletond({J{"a", -1, JointKind::root, V3(NAN, 0, 0)}}), Catch::Contains("offset"));
  gkc::Skeletond s;
  s.add_joint("a", "", JointKind::root, V3::Zero());
  CHECK_THROWS_WITH(s.add_joint("b", "zz", JointKind::ball, V3::Zero()), Catch::Contains("unknown parent 'zz'"));
  CHECK_THROWS_WITH(s.index("zz"), Catch::Contains("no joint named 'zz'"));
}

TEST_CASE("text description: parse, round trip, errors with line numbers", "[skeleton][text]") {
  const gkc::Skeletond s = gkc::skeleton_from_string(kArm);
  REQUIRE(s.size() == 4);
  CHECK(s.joint(2).kind == JointKind::hinge);
  CHECK((s.joint(2).axis - V3(0, 0, 1)).norm() == 0.0);
  CHECK(s.joint(3).parent == 2);
  CHECK((s.joint(1).offset - V3(0.2, 0, 0.4)).norm() == 0.0);
  const gkc::Skeletond back = gkc::skeleton_from_string(gkc::to_string(s));
  REQUIRE(back.size() == s.size());
  for (int l = 0; l < s.size(); ++l) {
    CHECK(back.joint(l).name == s.joint(l).name);
    CHECK(back.joint(l).parent == s.joint(l).parent);
    CHECK(back.joint(l).kind == s.joint(l).kind);
    CHECK((back.joint(l).offset - s.joint(l).offset).norm() == 0.0);
    CHECK((back.joint(l).axis - s.joint(l).axis).norm() < 1e-16);
  }
  const auto t = gkc_test::random_tree<double>(30, 7);
  CHECK(gkc::skeleton_from_string(gkc::to_string(t)).num_parameters() == t.num_parameters());

  CHECK_THROWS_WITH(gkc::skeleton_from_string("root a - 0 0 0\nsocket b a 0 0 0\n"),
                    Catch::Contains("<string>:2") && Catch::Contains("unknown joint kind 'socket'"));
  CHECK_THROWS_WITH(gkc::skeleton_from_string("root a - 0 0\n"), Catch::Contains(":1") && Catch::Contains("needs 6 fields"));
  CHECK_THROWS_WITH(gkc::skeleton_from_string("root a - 0 0 0\nhinge b a 0 0 0\n"), Catch::Contains(":2") && Catch::Contains("needs 9 fields"));
  CHECK_THROWS_WITH(gkc::skeleton_from_string("root a - 0 0 1x\n"), Catch::Contains("'1x' is not a number"));
  CHECK_THROWS_WITH(gkc::skeleton_from_string("root a - 0 0 0\nball b c 0 0 0\n"), Catch::Contains(":2") && Catch::Contains("unknown parent 'c'"));
  CHECK_THROWS_WITH(gkc::skeleton_from_string("ball a b 0 0 0\n"), Catch::Contains("unknown parent"));
  CHECK_THROWS_WITH(gkc::skeleton_from_string("root a - 0 0 0\nroot b - 0 0 0\n"), Catch::Contains(":2") && Catch::Contains("second root"));
  CHECK_THROWS_WITH(gkc::skeleton_from_string("# nothing\n\n"), Catch::Contains("no joints"));
  CHECK_THROWS_AS(gkc::load_skeleton<double>("/nonexistent/skeleton.txt"), std::runtime_error);
}

TEST_CASE("pose vector: rest pose, name-based access, validation", "[skeleton][pose]") {
  const gkc::Skeletond s = gkc::skeleton_from_string(kArm);
  gkc::PoseVector<double> theta = gkc::rest_pose(s);
  Eigen::VectorXd expected(13);
  expected << 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 1;
  CHECK(theta == expected);

  gkc::set_translation(s, theta, V3(1, 2, 3));
  CHECK(gkc::translation(s, theta) == V3(1, 2, 3));
  CHECK(theta.head<3>() == V3(1, 2, 3));
  gkc::set_joint_quaternion(s, theta, "shoulder_l", Eigen::Vector4d(0, 0, 2, 2));
  CHECK(theta.segment<4>(7) == Eigen::Vector4d(0, 0, 2, 2));
  CHECK(gkc::joint_quaternion(s, theta, "shoulder_l") == Eigen::Vector4d(0, 0, 2, 2));
  gkc::set_hinge_angle(s, theta, "elbow_l", 0.7);
  CHECK(gkc::hinge_angle(s, theta, "elbow_l") == Approx(0.7));
  CHECK((gkc::joint_quaternion(s, theta, "elbow_l") - gkc::axis_angle_quaternion<double>(V3::UnitZ(), 0.7)).norm() < 1e-15);
  gkc::set_joint_axis_angle(s, theta, "pelvis", V3(0, 0, 5), 0.4);
  CHECK((theta.segment<4>(3) - gkc::axis_angle_quaternion<double>(V3::UnitZ(), 0.4)).norm() < 1e-15);
  CHECK(gkc::joint_parameters(s, theta, "elbow_l").size() == 2);
  gkc::joint_parameters(s, theta, "elbow_l")[1] = 3.0;
  CHECK(theta[12] == 3.0);
  CHECK(gkc::joint_parameters(s, theta, "hand_l").size() == 0);
  CHECK_NOTHROW(gkc::check_pose(s, theta));

  CHECK_THROWS_WITH(gkc::set_hinge_angle(s, theta, "shoulder_l", 0.1), Catch::Contains("not a hinge"));
  CHECK_THROWS_WITH(gkc::set_joint_quaternion(s, theta, "elbow_l", Eigen::Vector4d(0, 0, 0, 1)), Catch::Contains("not a ball or root"));
  CHECK_THROWS_WITH(gkc::set_joint_quaternion(s, theta, "shoulder_l", Eigen::Vector4d::Zero()), Catch::Contains("zero or not finite"));
  CHECK_THROWS_WITH(gkc::hinge_angle(s, theta, "wrist"), Catch::Contains("no joint named 'wrist'"));

  gkc::PoseVector<double> bad = theta;
  bad.conservativeResize(12);
  CHECK_THROWS_WITH(gkc::check_pose(s, bad), Catch::Contains("12 entries") && Catch::Contains("needs 13"));
  CHECK_THROWS_AS(gkc::translation(s, bad), std::invalid_argument);
  bad = theta;
  bad.segment<4>(7).setZero();
  CHECK_THROWS_WITH(gkc::check_pose(s, bad), Catch::Contains("joint 'shoulder_l'") && Catch::Contains("zero"));
  bad = theta;
  bad.segment<2>(11).setZero();
  CHECK_THROWS_WITH(gkc::check_pose(s, bad), Catch::Contains("joint 'elbow_l'") && Catch::Contains("hinge pair"));
  bad = theta;
  bad[1] = NAN;
  CHECK_THROWS_WITH(gkc::check_pose(s, bad), Catch::Contains("joint 'pelvis'") && Catch::Contains("entry 1"));
  CHECK_THROWS_WITH(gkc::check_pose(gkc::Skeletond(), Eigen::VectorXd()), Catch::Contains("no joints"));

  gkc::Skeletond fixed_base;
  fixed_base.add_joint("base", "", JointKind::ball, V3::Zero());
  gkc::PoseVector<double> q = gkc::rest_pose(fixed_base);
  CHECK_THROWS_WITH(gkc::translation(fixed_base, q), Catch::Contains("no translation"));
}
