/// @file
/// Bridge from a MocapSkeleton + Euler channels (ASF/AMC, BVH, walker) to the articulated layer's Skeleton + pose Θ.
///
/// Both layers compose world transforms the same way, G_j = G_par R_j and p_j = p_par + G_par o_j
/// (mocap/forward_kinematics.hpp, skeleton/forward_kinematics.hpp, eq. 6.1); they differ only in
/// how R_j is parameterised and in units. The conversion per joint j of the mocap skeleton:
/// - R_j = C_j E_j(θ) C_jᵀ (C_j the ASF axis, E_j the Euler product of the joint's rotation
///   channels in the skeleton's EulerComposition);
/// - joint 0 → JointKind::root: Θ[0..2] = t = the root's translation channels (zero on axes
///   without one), o_0 = the root offset with those axes zeroed (mocap: a translation channel
///   replaces that offset coordinate), Θ[3..6] = the quaternion of R_0;
/// - 2 or 3 rotation channels → JointKind::ball with the quaternion [x, y, z, w] of R_j;
/// - 1 rotation channel about axis e_a → JointKind::hinge with axis C_j e_a (in the parent's frame,
///   since C R_a(θ) Cᵀ is the rotation by θ about C e_a) and [s, c] = [sin(θ/2), cos(θ/2)];
/// - no channels → JointKind::fixed;
/// - offsets × unit_mm / output_unit_mm (default metres, the articulated layer's unit).
/// Joint indices and names are kept (joint j ↔ joint j), so the articulated FK position of joint j
/// times output_unit_mm equals MocapFk's origin of joint j in millimetres. The way back,
/// channels_from_articulated, turns poses Θ (e.g. tracking results) into channels for write_bvh /
/// write_amc.
#pragma once

#include <gkc/core/assert.hpp>
#include <gkc/mocap/forward_kinematics.hpp>
#include <gkc/mocap/skeleton.hpp>
#include <gkc/skeleton/pose.hpp>
#include <gkc/skeleton/skeleton.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace gkc {

/// Options of articulated_skeleton.
struct ArticulatedConversionOptions {
  double output_unit_mm = 1000.0;  ///< millimetres per output length unit, default 1000 (metres, as gkc/skeleton);
                                   ///< 1 gives millimetres
  bool end_sites = false;          ///< also append a fixed joint "<name>_end" at every end site (has_end_site),
                                   ///< after the N mocap joints, so leaf segments get their distal point; default off
  void validate() const {
    if (!(output_unit_mm > 0) || !std::isfinite(output_unit_mm))
      throw std::invalid_argument("ArticulatedConversionOptions.output_unit_mm must be positive and finite");
  }
};

namespace internal {
/// Throws unless only joint 0 has translation channels (the articulated layer translates only its root).
inline void check_articulated_channels(const MocapSkeleton& s, const char* who) {
  s.validate();
  for (int j = 1; j < s.size(); ++j)
    for (Channel c : s.channels[j])
      if (!is_rotation(c))
        throw std::invalid_argument(std::string(who) + ": joint " + std::to_string(j) + " ('" + s.names[j] + "') has translation channel " +
                                    channel_name(c) + "; the articulated layer translates only the root");
}

/// Quaternion of R_j = C_j E_j C_jᵀ from one frame's channels (plan from fk_plan).
template <class Scalar, class Derived>
Eigen::Quaternion<Scalar> joint_rotation_quaternion(const Eigen::Matrix3d& axis, const FkJoint& p, const Eigen::MatrixBase<Derived>& ch) {
  Eigen::Quaternion<Scalar> e = Eigen::Quaternion<Scalar>::Identity();
  for (int i = 0; i < p.nrot; ++i) {
    const Scalar a = Scalar(ch(p.rot_row[i])) * Scalar(EIGEN_PI / 180.0);
    e = e * Eigen::Quaternion<Scalar>(Eigen::AngleAxis<Scalar>(a, Eigen::Matrix<Scalar, 3, 1>::Unit(p.rot[i])));
  }
  if (!p.has_axis) return e;
  const Eigen::Quaternion<Scalar> c(axis.cast<Scalar>());
  return c * e * c.conjugate();
}
}  // namespace internal

/// The articulated-layer skeleton of a mocap skeleton (see the file comment for the joint map).
/// Throws std::invalid_argument when the mocap skeleton is invalid or a non-root joint has
/// translation channels.
template <class Scalar = double>
Skeleton<Scalar> articulated_skeleton(const MocapSkeleton& s, const ArticulatedConversionOptions& options = {}) {
  options.validate();
  internal::check_articulated_channels(s, "articulated_skeleton");
  using V3 = Eigen::Matrix<Scalar, 3, 1>;
  const double k = s.unit_mm / options.output_unit_mm;
  const auto plan = internal::fk_plan(s);
  Skeleton<Scalar> a;
  for (int j = 0; j < s.size(); ++j) {
    Joint<Scalar> joint;
    joint.name = s.names[j];
    joint.parent = s.parents[j];
    Eigen::Vector3d off = s.offsets[j];
    if (j == 0) {
      joint.kind = JointKind::root;
      for (int ax = 0; ax < 3; ++ax)
        if (plan[0].trans_row[ax] >= 0) off[ax] = 0;
    } else if (plan[j].nrot >= 2) {
      joint.kind = JointKind::ball;
    } else if (plan[j].nrot == 1) {
      joint.kind = JointKind::hinge;
      joint.axis = (s.axes[j].col(plan[j].rot[0])).cast<Scalar>();
    } else {
      joint.kind = JointKind::fixed;
    }
    joint.offset = (off * k).cast<Scalar>();
    a.add_joint(std::move(joint));
  }
  if (options.end_sites)
    for (int j = 0; j < s.size(); ++j)
      if (s.has_end_site[j]) a.add_joint(Joint<Scalar>{s.names[j] + "_end", j, JointKind::fixed, V3((s.end_offsets[j] * k).cast<Scalar>()), V3::UnitX()});
  return a;
}

/// Reusable converter of channel vectors to poses Θ of articulated_skeleton(s, options).
/// Construct once per skeleton; calls do not allocate. Quaternions are sign-continuous from call
/// to call (each is flipped to have a non-negative dot product with the previous one; the first
/// has w ≥ 0), so consecutive frames interpolate without a jump; the rotation is the same either way.
template <class Scalar>
class ArticulatedPoser {
 public:
  /// Throws as articulated_skeleton does. Keeps a pointer to `s`, which must outlive the poser.
  explicit ArticulatedPoser(const MocapSkeleton& s, const ArticulatedConversionOptions& options = {})
      : s_(&s), skeleton_(articulated_skeleton<Scalar>(s, options)), plan_(internal::fk_plan(s)) {
    k_ = Scalar(s.unit_mm / options.output_unit_mm);
    theta_ = rest_pose(skeleton_);
    first_ = true;
  }

  /// The articulated skeleton poses refer to.
  const Skeleton<Scalar>& skeleton() const { return skeleton_; }

  /// Θ of one frame: `channels` holds channel_count() values (degrees, length units).
  template <class Derived>
  const PoseVector<Scalar>& operator()(const Eigen::MatrixBase<Derived>& channels) {
    const MocapSkeleton& s = *s_;
    GKC_ASSERT(channels.size() == s.channel_count(), "ArticulatedPoser: channel vector has the wrong size");
    for (int j = 0; j < s.size(); ++j) {
      const internal::FkJoint& p = plan_[j];
      const int o = skeleton_.parameter_offset(j);
      const JointKind kind = skeleton_.joint(j).kind;
      if (kind == JointKind::fixed) continue;
      if (kind == JointKind::hinge) {
        const Scalar half = Scalar(channels(p.rot_row[0])) * Scalar(EIGEN_PI / 360.0);
        theta_[o] = std::sin(half);
        theta_[o + 1] = std::cos(half);
        continue;
      }
      int q = o;
      if (kind == JointKind::root) {
        for (int ax = 0; ax < 3; ++ax) theta_[o + ax] = p.trans_row[ax] >= 0 ? Scalar(channels(p.trans_row[ax])) * k_ : Scalar(0);
        q = o + 3;
      }
      const Eigen::Quaternion<Scalar> r = internal::joint_rotation_quaternion<Scalar>(s.axes[j], p, channels);
      Eigen::Matrix<Scalar, 4, 1> v(r.x(), r.y(), r.z(), r.w());
      const Scalar dot = first_ ? v[3] : v.dot(theta_.template segment<4>(q));
      if (dot < Scalar(0)) v = -v;
      theta_.template segment<4>(q) = v;
    }
    first_ = false;
    return theta_;
  }

 private:
  const MocapSkeleton* s_;
  Skeleton<Scalar> skeleton_;
  std::vector<internal::FkJoint> plan_;
  Scalar k_ = 1;
  PoseVector<Scalar> theta_;
  bool first_ = true;
};

/// Θ of one frame for articulated_skeleton(s, options) (allocates; use ArticulatedPoser in loops).
/// The quaternions have w ≥ 0. Throws std::invalid_argument when `channels` has the wrong length
/// or the skeleton cannot be converted.
template <class Scalar = double, class Derived>
PoseVector<Scalar> articulated_pose(const MocapSkeleton& s, const Eigen::MatrixBase<Derived>& channels,
                                    const ArticulatedConversionOptions& options = {}) {
  if (channels.size() != s.channel_count())
    throw std::invalid_argument("articulated_pose: " + std::to_string(channels.size()) + " channel values for a skeleton with " +
                                std::to_string(s.channel_count()) + " channels");
  ArticulatedPoser<Scalar> poser(s, options);
  return poser(channels);
}

/// Θ of every frame: num_parameters() × frames, column f from column f of `channels`
/// (channel_count() × frames), sign-continuous quaternions (ArticulatedPoser).
template <class Scalar = double, class Derived>
Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> articulated_poses(const MocapSkeleton& s, const Eigen::MatrixBase<Derived>& channels,
                                                                        const ArticulatedConversionOptions& options = {}) {
  if (channels.rows() != s.channel_count())
    throw std::invalid_argument("articulated_poses: motion has " + std::to_string(channels.rows()) + " channel rows, skeleton has " +
                                std::to_string(s.channel_count()));
  ArticulatedPoser<Scalar> poser(s, options);
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> out(poser.skeleton().num_parameters(), channels.cols());
  for (Eigen::Index f = 0; f < channels.cols(); ++f) out.col(f) = poser(channels.col(f));
  return out;
}

/// The inverse of articulated_poses: channels (channel_count() × frames; degrees, length units) of
/// the mocap skeleton `s` from poses Θ (num_parameters() × frames) of articulated_skeleton(s,
/// options). Per joint, M = C_jᵀ R_j C_j is decomposed into the joint's Euler channels (euler_angles;
/// a 2-channel joint as a 3-axis product with the missing axis in the middle, whose angle is
/// dropped, so poses outside the joint's 2-dof family are projected; a 1-channel joint by the angle
/// about its axis); angles continue the previous frame's (no ±180° jumps), the first frame's are
/// nearest 0. Root translation channels = Θ[0..2] / (unit_mm / output_unit_mm); a component on an
/// axis without a channel is dropped. Exact round trip: channels_from_articulated(s,
/// articulated_poses(s, c)) reproduces c up to multiples of 360° and the Euler branch (same
/// rotations, same joint positions). Throws std::invalid_argument on a wrong row count, a
/// non-finite or zero quaternion, or a skeleton that cannot be converted.
template <class Derived>
Eigen::MatrixXd channels_from_articulated(const MocapSkeleton& s, const Eigen::MatrixBase<Derived>& poses,
                                          const ArticulatedConversionOptions& options = {}) {
  const Skeleton<double> a = articulated_skeleton<double>(s, options);
  if (poses.rows() != a.num_parameters())
    throw std::invalid_argument("channels_from_articulated: poses have " + std::to_string(poses.rows()) + " rows, the articulated skeleton needs " +
                                std::to_string(a.num_parameters()));
  const auto plan = internal::fk_plan(s);
  const double k = s.unit_mm / options.output_unit_mm;
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(s.channel_count(), poses.cols());
  for (Eigen::Index f = 0; f < poses.cols(); ++f) {
    const Eigen::VectorXd theta = poses.col(f).template cast<double>();
    check_pose(a, theta);
    for (int j = 0; j < s.size(); ++j) {
      const internal::FkJoint& p = plan[j];
      const int o = a.parameter_offset(j);
      const JointKind kind = a.joint(j).kind;
      if (kind == JointKind::root)
        for (int ax = 0; ax < 3; ++ax)
          if (p.trans_row[ax] >= 0) out(p.trans_row[ax], f) = theta[o + ax] / k;
      if (p.nrot == 0) continue;
      Eigen::Matrix3d R;
      if (kind == JointKind::hinge) {
        Quaternion4<double> q;
        q << theta[o] * a.joint(j).axis, theta[o + 1];
        R = quaternion_rotation(q);
      } else {
        R = quaternion_rotation<double>(theta.segment<4>(kind == JointKind::root ? o + 3 : o));
      }
      const Eigen::Matrix3d M = s.axes[j].transpose() * R * s.axes[j];
      auto hint = [&](int i) { return f == 0 ? 0.0 : out(p.rot_row[i], f - 1); };
      auto wrap = [](double deg, double h) { return deg + 360.0 * std::round((h - deg) / 360.0); };
      if (p.nrot == 1) {  // M = R_a(θ)
        const int ax = p.rot[0], i = (ax + 1) % 3, kk = (ax + 2) % 3;
        out(p.rot_row[0], f) = wrap(std::atan2(M(kk, i), M(i, i)) * 180.0 / EIGEN_PI, hint(0));
      } else if (p.nrot == 2) {  // M = R_o0 · R_m(≈0) · R_o1, outermost first
        const int m = 3 - p.rot[0] - p.rot[1];
        const Eigen::Vector3d e = euler_angles(M, {p.rot[0], m, p.rot[1]}, EulerComposition::first_outermost,
                                               Eigen::Vector3d(hint(0), 0.0, hint(1)));
        out(p.rot_row[0], f) = e[0];
        out(p.rot_row[1], f) = e[2];
      } else {
        const Eigen::Vector3d e = euler_angles(M, {p.rot[0], p.rot[1], p.rot[2]}, EulerComposition::first_outermost,
                                               Eigen::Vector3d(hint(0), hint(1), hint(2)));
        for (int i = 0; i < 3; ++i) out(p.rot_row[i], f) = e[i];
      }
    }
  }
  return out;
}

}  // namespace gkc
