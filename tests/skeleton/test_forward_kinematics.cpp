#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <gkc/skeleton.hpp>
#include <gkc/testing/finite_difference.hpp>
#include <gkc/testing/tolerance.hpp>
#include <random>

#include "skeleton/random_tree.hpp"

using V3 = Eigen::Vector3d;

namespace {
const char* kArmFk = R"(
root  pelvis     -          0 0 1.0
ball  shoulder_l pelvis     0.2 0 0.4
hinge elbow_l    shoulder_l 0.3 0 0     0 0 1
fixed hand_l     elbow_l    0.25 0 0
)";
}

TEST_CASE("forward kinematics against hand-computed poses", "[skeleton][fk]") {
  const gkc::Skeletond s = gkc::skeleton_from_string(kArmFk);
  const double half_pi = std::acos(0.0);
  gkc::PoseVector<double> theta = gkc::rest_pose(s);

  // Rest pose: positions are the running sums of offsets, rotations identity.
  auto rest = gkc::forward_kinematics(s, theta);
  CHECK((rest.position[3] - V3(0.75, 0, 1.4)).norm() < 1e-15);
  CHECK((rest.rotation[3] - Eigen::Matrix3d::Identity()).norm() < 1e-15);

  // t = (1, 2, 3); shoulder 90° about z; elbow 90° about z.
  gkc::set_translation(s, theta, V3(1, 2, 3));
  gkc::set_joint_axis_angle(s, theta, "shoulder_l", V3::UnitZ(), half_pi);
  gkc::set_hinge_angle(s, theta, "elbow_l", half_pi);
  auto st = gkc::forward_kinematics(s, theta);
  CHECK((st.position[0] - V3(1, 2, 4)).norm() < 1e-14);
  CHECK((st.position[1] - V3(1.2, 2, 4.4)).norm() < 1e-14);
  CHECK((st.position[2] - V3(1.2, 2.3, 4.4)).norm() < 1e-14);  // R_z(90°)(0.3, 0, 0) = (0, 0.3, 0)
  CHECK((st.position[3] - V3(0.95, 2.3, 4.4)).norm() < 1e-14);  // R_z(180°)(0.25, 0, 0) = (−0.25, 0, 0)
  CHECK((st.rotation[3] - Eigen::AngleAxisd(2 * half_pi, V3::UnitZ()).toRotationMatrix()).norm() < 1e-14);

  // Additionally the pelvis 90° about x: R_x(90°) maps (x, y, z) to (x, −z, y).
  gkc::set_joint_axis_angle(s, theta, "pelvis", V3::UnitX(), half_pi);
  st = gkc::forward_kinematics(s, theta);
  CHECK((st.position[1] - V3(1.2, 1.6, 4)).norm() < 1e-14);
  // Shoulder frame G1 = R_x R_z: elbow offset (0.3,0,0) → R_x(0, 0.3, 0) = (0, 0, 0.3).
  CHECK((st.position[2] - V3(1.2, 1.6, 4.3)).norm() < 1e-14);
  CHECK((st.position[3] - V3(0.95, 1.6, 4.3)).norm() < 1e-14);

  // An un-normalised quaternion is the same rotation.
  gkc::PoseVector<double> scaled = theta;
  scaled.segment<4>(7) *= 3.0;
  scaled.segment<2>(11) *= 0.2;
  const auto ss = gkc::forward_kinematics(s, scaled);
  for (int l = 0; l < 4; ++l) CHECK((ss.position[std::size_t(l)] - st.position[std::size_t(l)]).norm() < 1e-14);

  // T_l = T_par(l) · [I o_l; 0 1] · [R_l 0; 0 1] (eq. 6.1).
  for (int l = 1; l < 4; ++l) {
    Eigen::Matrix4d local = Eigen::Matrix4d::Identity();
    local.topLeftCorner<3, 3>() = st.local[std::size_t(l)];
    local.topRightCorner<3, 1>() = s.joint(l).offset;
    CHECK((st.transform(l) - st.transform(s.parent(l)) * local).norm() < 1e-14);
  }
}

TEST_CASE("forward kinematics rejects a malformed pose", "[skeleton][fk]") {
  const gkc::Skeletond s = gkc::skeleton_from_string(kArmFk);
  gkc::KinematicState<double> st;
  CHECK_THROWS_WITH(gkc::forward_kinematics(s, Eigen::VectorXd::Zero(5), st), Catch::Contains("5 entries"));
  gkc::PoseVector<double> theta = gkc::rest_pose(s);
  theta.segment<4>(3).setZero();
  CHECK_THROWS_WITH(gkc::forward_kinematics(s, theta, st), Catch::Contains("'pelvis'"));
}

TEMPLATE_TEST_CASE("backward kinematics matches central differences on a random 30-joint tree", "[skeleton][fk]", float, double) {
  using S = TestType;
  const auto sd = gkc_test::random_tree<double>(30, 11);
  const auto s = sd.template cast<S>();
  std::mt19937 rng(12);
  std::normal_distribution<double> g(0.0, 1.0);
  // E = Σ_l a_lᵀ p_l + Σ_l ⟨B_l, G_l⟩: a linear functional of every world transform.
  std::vector<Eigen::Vector3d> a(30);
  std::vector<Eigen::Matrix3d> B(30);
  for (int l = 0; l < 30; ++l) {
    a[std::size_t(l)] = V3(g(rng), g(rng), g(rng));
    B[std::size_t(l)] = Eigen::Matrix3d::NullaryExpr([&](Eigen::Index, Eigen::Index) { return g(rng); });
  }
  auto energy = [&](const Eigen::VectorXd& x) {
    gkc::KinematicState<double> st;
    gkc::forward_kinematics(sd, x, st, false);
    double e = 0;
    for (int l = 0; l < 30; ++l)
      e += a[std::size_t(l)].dot(st.position[std::size_t(l)]) + (B[std::size_t(l)].array() * st.rotation[std::size_t(l)].array()).sum();
    return e;
  };
  gkc::KinematicState<S> st;
  std::vector<Eigen::Matrix<S, 3, 3>> G_bar(30);
  std::vector<Eigen::Matrix<S, 3, 1>> p_bar(30);
  gkc::PoseVector<S> J;
  for (unsigned trial = 0; trial < 5; ++trial) {
    const gkc::PoseVector<double> theta = gkc_test::random_pose(sd, 100 + trial);
    gkc::forward_kinematics(s, gkc::PoseVector<S>(theta.cast<S>()), st, true);
    for (int l = 0; l < 30; ++l) {
      G_bar[std::size_t(l)] = B[std::size_t(l)].cast<S>();
      p_bar[std::size_t(l)] = a[std::size_t(l)].cast<S>();
    }
    gkc::backward_kinematics(s, st, G_bar, p_bar, J);
    const Eigen::VectorXd fd = gkc::testing::central_difference_gradient(energy, theta);
    CHECK(gkc::testing::relative_error(J, fd) < gkc::testing::Tolerance<S>::gradient);
    // Fixed joints own no parameters, and a quaternion's gradient is orthogonal to it (scale invariance).
    for (int l = 0; l < s.size(); ++l) {
      if (s.joint(l).kind != gkc::JointKind::ball) continue;
      const int o = s.parameter_offset(l);
      CHECK(std::abs(double(J.template segment<4>(o).dot(theta.template segment<4>(o).cast<S>()))) <
            1e-4 * fd.norm());
    }
  }
}
