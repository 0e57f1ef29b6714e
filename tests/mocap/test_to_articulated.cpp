// The mocap → articulated-layer bridge: gkc/skeleton FK on the converted skeleton and pose equals MocapFk.
#include <catch2/catch.hpp>
#include <gkc/io/mocap.hpp>
#include <gkc/mocap.hpp>
#include <gkc/skeleton/forward_kinematics.hpp>

#include <filesystem>
#include <random>

#include "mocap/mocap_test_data.hpp"

namespace {

/// Largest distance (mm) and rotation-matrix difference between MocapFk and gkc/skeleton FK on the
/// converted skeleton, over the given frames of a motion (channel_count() × frames).
template <class Scalar>
std::pair<double, double> articulated_fk_gap(const gkc::MocapSkeleton& s, const Eigen::MatrixXd& channels, int stride = 1) {
  using M = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  const M ch = channels.cast<Scalar>();
  gkc::MocapFk<double> fk(s);
  gkc::ArticulatedPoser<Scalar> poser(s);
  gkc::KinematicState<Scalar> state;
  double dp = 0, dr = 0;
  for (Eigen::Index f = 0; f < ch.cols(); f += stride) {
    const auto& pose = fk(channels.col(f));
    gkc::forward_kinematics(poser.skeleton(), poser(ch.col(f)), state, false);
    for (int j = 0; j < s.size(); ++j) {
      dp = std::max(dp, (state.position[std::size_t(j)].template cast<double>() * 1000.0 - pose.origins.col(j)).norm());
      dr = std::max(dr, (state.rotation[std::size_t(j)].template cast<double>() - pose.rotations.block<3, 3>(0, 3 * j)).cwiseAbs().maxCoeff());
    }
  }
  return {dp, dr};
}

}  // namespace

TEST_CASE("articulated skeleton of an ASF: joint kinds, hinge axes, offsets in metres", "[mocap][articulated][data]") {
  MOCAP_DATA(asf, "cmu/35/35.asf");
  const gkc::MocapSkeleton s = gkc::read_asf(asf.string());
  const gkc::Skeletond a = gkc::articulated_skeleton(s);
  REQUIRE(a.size() == s.size());
  CHECK(a.joint(0).kind == gkc::JointKind::root);
  CHECK(a.joint(a.index("lfemur")).kind == gkc::JointKind::ball);     // rx ry rz
  CHECK(a.joint(a.index("lfoot")).kind == gkc::JointKind::ball);      // rx rz
  CHECK(a.joint(a.index("ltibia")).kind == gkc::JointKind::hinge);    // rx
  CHECK(a.joint(a.index("lhipjoint")).kind == gkc::JointKind::fixed); // no dof
  // Θ: root 7 + 4 per 2–3-dof bone + 2 per 1-dof bone; CMU: 21 ball, 8 hinge joints.
  int balls = 0, hinges = 0;
  for (int j = 1; j < s.size(); ++j) {
    int rot = 0;
    for (auto c : s.channels[j]) rot += gkc::is_rotation(c);
    balls += rot >= 2;
    hinges += rot == 1;
  }
  CHECK(a.num_parameters() == 7 + 4 * balls + 2 * hinges);
  // ltibia: `axis 0 0 20 XYZ`, `dof rx`, so the hinge axis is C e_x = (cos 20°, sin 20°, 0).
  const double r = 20 * EIGEN_PI / 180;
  CHECK((a.joint(a.index("ltibia")).axis - Eigen::Vector3d(std::cos(r), std::sin(r), 0)).norm() < 1e-12);
  // Offsets: the parent bone's vector, CMU units × 25.4/0.45 mm, in metres.
  const int lt = s.find("ltibia");
  CHECK((a.joint(lt).offset - s.offsets[lt] * (25.4 / 0.45) / 1000).norm() < 1e-15);
  gkc::ArticulatedConversionOptions mm;
  mm.output_unit_mm = 1;
  CHECK((gkc::articulated_skeleton(s, mm).joint(lt).offset - s.offsets[lt] * (25.4 / 0.45)).norm() < 1e-12);
  // End sites as extra fixed joints after the mocap joints.
  gkc::ArticulatedConversionOptions ends;
  ends.end_sites = true;
  const gkc::Skeletond e = gkc::articulated_skeleton(s, ends);
  CHECK(e.size() == 2 * s.size() - 1);  // every ASF bone has an end site, the root none
  CHECK(e.joint(e.index("ltoes_end")).parent == s.find("ltoes"));
}

TEMPLATE_TEST_CASE("gkc/skeleton FK on the converted CMU 35_01 equals the mocap FK (every frame)", "[mocap][articulated][data]", float, double) {
  MOCAP_DATA(asf, "cmu/35/35.asf");
  MOCAP_DATA(amc, "cmu/35/35_01.amc");
  const gkc::MocapSkeleton s = gkc::read_asf(asf.string());
  const gkc::MocapMotion m = gkc::read_amc(amc.string(), s);
  const auto [dp, dr] = articulated_fk_gap<TestType>(s, m.channels);
  // double: 1e-6 mm as the issue demands; float: ~1e-7 relative × a few dozen operations × 2500 mm.
  CHECK(dp < (std::is_same<TestType, float>::value ? 0.05 : 1e-6));
  CHECK(dr < (std::is_same<TestType, float>::value ? 1e-5 : 1e-12));
}

TEST_CASE("gkc/skeleton FK on converted BVH skeletons equals the mocap FK", "[mocap][articulated][data]") {
  // A cgspeed conversion (ZYX channels, 6 root channels) and CMU's own 16_15.bvh (ZXY channels).
  for (const char* rel : {"cmu_bvh/02/02_02.bvh", "cmu/16/16_15.bvh", "cmu_bvh/32/32_01.bvh"}) {
    INFO(rel);
    MOCAP_DATA(file, rel);
    const auto b = gkc::read_bvh(file.string(), {gkc::cmu_length_unit_mm});
    const auto [dp, dr] = articulated_fk_gap<double>(b.skeleton, b.motion.channels);
    CHECK(dp < 1e-6);
    CHECK(dr < 1e-12);
  }
}

TEST_CASE("gkc/skeleton FK on the converted procedural walker equals the mocap FK; quaternions are sign-continuous", "[mocap][articulated]") {
  for (int i : {0, 7, 19}) {
    INFO("walker " << i);
    const gkc::WalkerSubject w = gkc::make_walker(i, {2});
    const auto [dp, dr] = articulated_fk_gap<double>(w.skeleton, w.motion.channels);
    CHECK(dp < 1e-6);
    CHECK(dr < 1e-12);
    const Eigen::MatrixXd theta = gkc::articulated_poses(w.skeleton, w.motion.channels);
    const gkc::Skeletond a = gkc::articulated_skeleton(w.skeleton);
    REQUIRE(theta.rows() == a.num_parameters());
    REQUIRE(theta.cols() == w.motion.frames());
    for (int j = 0; j < a.size(); ++j) {
      const auto kind = a.joint(j).kind;
      if (kind != gkc::JointKind::ball && kind != gkc::JointKind::root) continue;
      const int o = a.parameter_offset(j) + (kind == gkc::JointKind::root ? 3 : 0);
      for (Eigen::Index f = 1; f < theta.cols(); ++f) CHECK(theta.col(f).segment<4>(o).dot(theta.col(f - 1).segment<4>(o)) > 0);
      CHECK(std::abs(theta.col(0).segment<4>(o).norm() - 1) < 1e-12);
    }
    // The single-frame form equals column f up to the quaternion sign.
    const Eigen::VectorXd one = gkc::articulated_pose(w.skeleton, w.motion.channels.col(5));
    gkc::KinematicState<double> s1, s2;
    gkc::forward_kinematics(a, one, s1, false);
    gkc::forward_kinematics(a, Eigen::VectorXd(theta.col(5)), s2, false);
    for (int j = 0; j < a.size(); ++j) CHECK((s1.position[std::size_t(j)] - s2.position[std::size_t(j)]).norm() < 1e-15);
  }
}

TEST_CASE("conversion bad input: translation on a non-root joint, wrong channel count, bad options", "[mocap][articulated][errors]") {
  gkc::MocapSkeleton s = gkc::cmu_template_skeleton();
  const Eigen::VectorXd ch = Eigen::VectorXd::Zero(s.channel_count());
  CHECK_THROWS_WITH(gkc::articulated_pose(s, Eigen::VectorXd::Zero(3)), Catch::Contains("3 channel values"));
  CHECK_THROWS_WITH(gkc::articulated_poses(s, Eigen::MatrixXd::Zero(5, 2)), Catch::Contains("5 channel rows"));
  gkc::ArticulatedConversionOptions bad;
  bad.output_unit_mm = 0;
  CHECK_THROWS_WITH(gkc::articulated_skeleton(s, bad), Catch::Contains("output_unit_mm"));
  const int lt = s.find("ltibia");
  s.channels[lt].push_back(gkc::Channel::ty);
  s.limits.insert(s.limits.begin() + s.channel_starts()[lt], Eigen::Vector2d(-1, 1));
  CHECK_THROWS_WITH(gkc::articulated_skeleton(s), Catch::Contains("joint " + std::to_string(lt) + " ('ltibia') has translation channel ty"));
}

TEST_CASE("channels_from_articulated inverts articulated_poses: same channels (mod 360°) and positions", "[mocap][articulated][data]") {
  MOCAP_DATA(asf, "cmu/35/35.asf");
  MOCAP_DATA(amc, "cmu/35/35_01.amc");
  MOCAP_DATA(bvh, "cmu_bvh/32/32_01.bvh");  // root rotation near ±180°
  const gkc::MocapSkeleton s = gkc::read_asf(asf.string());
  const gkc::MocapMotion m = gkc::read_amc(amc.string(), s);
  const auto b = gkc::read_bvh(bvh.string(), {gkc::cmu_length_unit_mm});
  const gkc::WalkerSubject w = gkc::make_walker(4, {1});
  for (const auto* sm : {&s, &b.skeleton, &w.skeleton}) {
    const gkc::MocapMotion& mo = sm == &s ? m : sm == &b.skeleton ? b.motion : w.motion;
    INFO(sm->names[1]);
    const Eigen::MatrixXd theta = gkc::articulated_poses(*sm, mo.channels);
    const Eigen::MatrixXd back = gkc::channels_from_articulated(*sm, theta);
    REQUIRE(back.rows() == mo.channels.rows());
    // Positions agree (both Euler branches give the same rotation).
    CHECK((gkc::joint_positions(*sm, back) - gkc::joint_positions(*sm, mo.channels)).cwiseAbs().maxCoeff() < 1e-6);
    // Channels themselves: 35_01 and the walker keep |middle angle| < 90°, the branch the first frame
    // (nearest 0) and continuity pick, so they come back modulo 360°.
    if (sm == &b.skeleton) continue;
    Eigen::MatrixXd diff = back - mo.channels;
    diff = diff.unaryExpr([](double x) { return x - 360.0 * std::round(x / 360.0); });
    CHECK(diff.cwiseAbs().maxCoeff() < 1e-7);
  }
  CHECK_THROWS_WITH(gkc::channels_from_articulated(s, Eigen::MatrixXd::Zero(3, 1)), Catch::Contains("poses have 3 rows"));
  Eigen::MatrixXd zero = gkc::articulated_poses(s, m.channels.leftCols(1));
  zero.col(0).segment<4>(3).setZero();  // root quaternion
  CHECK_THROWS_WITH(gkc::channels_from_articulated(s, zero), Catch::Contains("joint 'root'"));
}
