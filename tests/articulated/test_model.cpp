#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <gkc/articulated.hpp>

#include "articulated/random_model.hpp"

using V3 = Eigen::Vector3d;
using M3 = Eigen::Matrix3d;

TEST_CASE("binding and posing: rest pose reproduces the rest kernels", "[articulated][model]") {
  const auto sk = gkc_test::random_tree<double>(30, 201);
  const auto kernels = gkc_test::random_kernels(sk, 202);
  const auto model = gkc_test::build_model<double>(sk, kernels);
  REQUIRE(model.size() == 60);
  const auto posed = gkc::pose_model(model, gkc::rest_pose(model.skeleton()));
  Eigen::Index a = 0, b = 0;
  for (const auto& k : kernels) {
    if (k.anisotropic) {
      CHECK((posed.anisotropic.means.col(a) - k.mean).norm() < 1e-14);
      CHECK((posed.anisotropic.covariance(a) - k.covariance).norm() < 1e-14);
      CHECK(model.anisotropic_segment(a) == k.segment);
      ++a;
    } else {
      CHECK((posed.isotropic.means.col(b) - k.mean).norm() < 1e-14);
      CHECK(posed.isotropic.variances[b] == k.covariance(0, 0));
      ++b;
    }
  }
  const auto rest_a = model.rest_anisotropic();
  const auto rest_i = model.rest_isotropic();
  CHECK((rest_a.means - posed.anisotropic.means).norm() < 1e-14);
  CHECK((rest_i.means - posed.isotropic.means).norm() < 1e-14);
}

TEST_CASE("posing: a kernel follows its segment's transform (eqs. 6.2-6.3)", "[articulated][model]") {
  const auto sk = gkc_test::random_tree<double>(30, 211);
  const auto kernels = gkc_test::random_kernels(sk, 212);
  const auto model = gkc_test::build_model<double>(sk, kernels);
  const gkc::PoseVector<double> theta = gkc_test::random_pose(sk, 213);
  const auto kin = gkc::forward_kinematics(sk, theta);
  const auto posed = gkc::pose_model(model, theta);
  Eigen::Index a = 0, b = 0;
  for (const auto& k : kernels) {
    // μ = T_l (μ_rest − rest position of joint l), Σ = G_l Σ̃ G_lᵀ.
    const Eigen::Vector4d local((k.mean - sk.rest_position(k.segment)).homogeneous());
    const V3 mu = (kin.transform(k.segment) * local).head<3>();
    const M3& G = kin.rotation[std::size_t(k.segment)];
    if (k.anisotropic) {
      CHECK((posed.anisotropic.means.col(a) - mu).norm() < 1e-13);
      CHECK((posed.anisotropic.covariance(a) - G * k.covariance * G.transpose()).norm() < 1e-14);
      ++a;
    } else {
      CHECK((posed.isotropic.means.col(b) - mu).norm() < 1e-13);
      ++b;
    }
  }
}

TEST_CASE("segment volumes and scales (eq. 6.6)", "[articulated][model]") {
  gkc::Skeletond sk;
  sk.add_joint("root", "", gkc::JointKind::root, V3::Zero());
  sk.add_joint("arm", "root", gkc::JointKind::ball, V3(0.3, 0, 0));
  gkc::ArticulatedModeld m(sk);
  const gkc::Anisotropic3d big(V3(0, 0, 0), V3(0.04, 0.01, 0.09).asDiagonal().toDenseMatrix());
  const gkc::Isotropic3d small(V3(0.4, 0, 0), 0.0025);
  m.add(big, "root");
  m.add(small, 1);
  m.add(small, "arm");
  const double pi = std::acos(-1.0);
  CHECK(m.segment_volume(0) == Approx(std::sqrt(std::pow(2 * pi, 3) * 0.04 * 0.01 * 0.09)));
  CHECK(m.segment_volume(1) == Approx(2 * std::pow(2 * pi * 0.0025, 1.5)));
  CHECK(m.segment_scale(0) == Approx(1 / m.segment_volume(0)));
  CHECK(m.segment_scale(2) == Approx(1 / m.segment_volume(1)));
  CHECK(m.num_anisotropic() == 1);
  CHECK(m.num_isotropic() == 2);
  CHECK((m.isotropic_local_means().col(0) - V3(0.1, 0, 0)).norm() < 1e-15);
  CHECK_THROWS_WITH(m.add(small, 2), Catch::Contains("segment 2 out of range"));
  CHECK_THROWS_WITH(m.add(small, "leg"), Catch::Contains("no joint named 'leg'"));
  CHECK_THROWS_AS(gkc::ArticulatedModeld(gkc::Skeletond()), std::invalid_argument);
}

TEST_CASE("body preset: 43 parameters, 13 anisotropic Gaussians, 57-kernel auxiliary SoG", "[articulated][presets]") {
  const auto model = gkc::body_model<double>();
  const auto& sk = model.skeleton();
  CHECK(sk.num_parameters() == gkc::PresetDimensions::body_parameters);
  CHECK(sk.size() == gkc::PresetDimensions::body_joints);
  CHECK(model.num_anisotropic() == gkc::PresetDimensions::body_kernels);
  CHECK(model.num_isotropic() == 0);
  CHECK(sk.joint(0).kind == gkc::JointKind::root);
  for (int l = 1; l < sk.size(); ++l) CHECK(sk.joint(l).kind == gkc::JointKind::ball);
  for (int l = 0; l < sk.size(); ++l) CHECK(model.segment_volume(l) > 0);
  // Left/right mirror symmetry of the rest template in x.
  const auto rest = model.rest_anisotropic();
  const M3 mirror = V3(-1, 1, 1).asDiagonal();
  for (int pair : {0, 2, 5, 6, 9, 10}) {
    const int other = pair <= 2 ? pair + 1 : pair + 2;
    CHECK((mirror * rest.means.col(pair) - rest.means.col(other)).norm() < 1e-14);
    CHECK((mirror * rest.covariance(pair) * mirror - rest.covariance(other)).norm() < 1e-14);
  }
  // Plausible adult sizes: head top ≈ 1.75 m, hands span ≈ 1.75 m, feet at the floor.
  const double head_top = rest.means(2, 4) + 2 * std::sqrt(rest.covariance(4)(2, 2));
  CHECK(head_top == Approx(1.78).margin(0.05));
  const double foot = rest.means(2, 10) - 2 * std::sqrt(rest.covariance(10)(2, 2));
  CHECK(foot == Approx(0.0).margin(0.05));

  const auto aux = gkc::body_auxiliary_model<double>();
  const auto map = gkc::body_auxiliary_mapping();
  CHECK(aux.num_isotropic() == gkc::PresetDimensions::body_auxiliary_kernels);
  CHECK(aux.skeleton().num_parameters() == 43);
  REQUIRE(int(map.size()) == 57);
  const auto aux_rest = aux.rest_isotropic();
  for (int k = 0; k < 57; ++k) CHECK(aux.isotropic_segment(k) == model.anisotropic_segment(map[std::size_t(k)]));
  // §6.4 second step: group means equal the 13 kernels' means; covariances positive definite.
  const auto mapped = gkc::auxiliary_to_anisotropic(aux_rest, map, 13);
  REQUIRE(mapped.size() == 13);
  for (int t = 0; t < 13; ++t) {
    CHECK((mapped.means.col(t) - rest.means.col(t)).norm() < 1e-12);
    CHECK(mapped.eigenvalues(t).minCoeff() > 0);
  }
  // Visible-kernel counting per segment as in §7.3.2 uses the same mapping: 4 per limb segment.
  std::vector<int> per_target(13, 0);
  for (int t : map) ++per_target[std::size_t(t)];
  CHECK(per_target == std::vector<int>{6, 6, 6, 6, 1, 4, 4, 4, 4, 4, 4, 4, 4});
}

TEST_CASE("auxiliary_to_anisotropic: second moments of each group", "[articulated][presets]") {
  gkc::IsotropicSet3d aux(3);
  aux.push_back(gkc::Isotropic3d(V3(0, 0, 0), 0.01));
  aux.push_back(gkc::Isotropic3d(V3(0.2, 0, 0), 0.01));
  aux.push_back(gkc::Isotropic3d(V3(1, 1, 1), 0.04));
  const auto out = gkc::auxiliary_to_anisotropic(aux, {0, 0, 1}, 2);
  CHECK((out.means.col(0) - V3(0.1, 0, 0)).norm() < 1e-15);
  M3 expected = 0.01 * M3::Identity();
  expected(0, 0) += 0.01;  // ¼ (0.2)²
  CHECK((out.covariance(0) - expected).norm() < 1e-15);
  CHECK((out.covariance(1) - 0.04 * M3::Identity()).norm() < 1e-15);
  CHECK_THROWS_WITH(gkc::auxiliary_to_anisotropic(aux, {0, 0}, 2), Catch::Contains("2 mapping entries for 3"));
  CHECK_THROWS_WITH(gkc::auxiliary_to_anisotropic(aux, {0, 0, 3}, 2), Catch::Contains("kernel 2 maps to 3"));
  CHECK_THROWS_WITH(gkc::auxiliary_to_anisotropic(aux, {0, 0, 0}, 2), Catch::Contains("target 1 has no kernels"));
}

TEST_CASE("hand preset: 47 parameters, 1-DoF and 3-DoF joints (Fig. 6.1 b)", "[articulated][presets]") {
  const auto model = gkc::hand_model<double>();
  const auto& sk = model.skeleton();
  CHECK(sk.num_parameters() == gkc::PresetDimensions::hand_parameters);
  CHECK(sk.size() == gkc::PresetDimensions::hand_joints);
  CHECK(model.num_anisotropic() == gkc::PresetDimensions::hand_kernels);
  int hinges = 0, balls = 0;
  for (const auto& j : sk.joints()) hinges += j.kind == gkc::JointKind::hinge, balls += j.kind == gkc::JointKind::ball;
  CHECK(hinges == 10);
  CHECK(balls == 5);
  // Middle fingertip ≈ 0.19 m from the wrist at rest.
  const int tip = sk.index("middle_tip");
  const double reach = sk.rest_position(tip)[2] + 0.022;
  CHECK(reach == Approx(0.19).margin(0.01));
  // Flexing a finger's hinge by 90° swings the distal kernel about the flexion axis.
  gkc::PoseVector<double> theta = gkc::rest_pose(sk);
  gkc::set_hinge_angle(sk, theta, "index_tip", std::acos(0.0));
  const auto posed = gkc::pose_model(model, theta);
  const int k = 2 + 3 * 1 + 2;  // index finger, distal phalanx
  const V3 joint = sk.rest_position(sk.index("index_tip"));
  const V3 rel = posed.anisotropic.means.col(k) - joint;
  CHECK((rel - V3(0, -0.010, 0)).norm() < 1e-12);  // R_x(90°)(0, 0, 0.01) = (0, −0.01, 0)
}
