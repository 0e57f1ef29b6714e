/// @file
/// Forward kinematics of a MocapSkeleton: Euler channels → world joint positions in millimetres.
#pragma once

#include <gkc/core/assert.hpp>
#include <gkc/mocap/skeleton.hpp>

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

namespace gkc {

/// World pose of every joint of one frame. Positions in millimetres.
template <class Scalar>
struct MocapPose {
  Eigen::Matrix<Scalar, 3, Eigen::Dynamic> origins;    ///< 3 × N, joint origins (mm)
  Eigen::Matrix<Scalar, 3, Eigen::Dynamic> ends;       ///< 3 × N, end sites (mm); = origin if none
  Eigen::Matrix<Scalar, 3, Eigen::Dynamic> rotations;  ///< 3 × 3N, block j = world rotation G_j
};

namespace internal {

/// Per-joint precomputation for FK: channel starts and the rotation channel axes.
struct FkJoint {
  int first = 0;           ///< first channel row
  int rot[3] = {0, 0, 0};  ///< rotation axes in composition order (outermost first)
  int rot_row[3] = {-1, -1, -1};
  int nrot = 0;
  int trans_row[3] = {-1, -1, -1};  ///< row of tx, ty, tz or −1
  bool has_axis = false;
};

inline std::vector<FkJoint> fk_plan(const MocapSkeleton& s) {
  std::vector<FkJoint> plan(s.channels.size());
  int row = 0;
  for (std::size_t j = 0; j < s.channels.size(); ++j) {
    FkJoint& p = plan[j];
    p.first = row;
    int rows[3], axes[3], n = 0;
    for (Channel c : s.channels[j]) {
      if (is_rotation(c)) {
        rows[n] = row;
        axes[n] = channel_axis(c);
        ++n;
      } else {
        p.trans_row[channel_axis(c)] = row;
      }
      ++row;
    }
    p.nrot = n;
    for (int i = 0; i < n; ++i) {
      const int k = s.composition == EulerComposition::first_outermost ? i : n - 1 - i;
      p.rot[i] = axes[k];
      p.rot_row[i] = rows[k];
    }
    p.has_axis = !s.axes[j].isIdentity(0.0);
  }
  return plan;
}

}  // namespace internal

/// Reusable FK state: plan and pose buffers. Construct once per skeleton; calls do not allocate.
template <class Scalar>
class MocapFk {
 public:
  using Mat3 = Eigen::Matrix<Scalar, 3, 3>;
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;

  /// Precondition: `skeleton.validate()` passes (checked here, throws std::invalid_argument).
  explicit MocapFk(const MocapSkeleton& skeleton) : s_(&skeleton) {
    skeleton.validate();
    plan_ = internal::fk_plan(skeleton);
    const int n = skeleton.size();
    pose_.origins.resize(3, n);
    pose_.ends.resize(3, n);
    pose_.rotations.resize(3, 3 * n);
    axes_.resize(n);
    offsets_.resize(3, n);
    ends_.resize(3, n);
    for (int j = 0; j < n; ++j) {
      axes_[j] = skeleton.axes[j].cast<Scalar>();
      offsets_.col(j) = skeleton.offsets[j].cast<Scalar>();
      ends_.col(j) = skeleton.end_offsets[j].cast<Scalar>();
    }
  }

  /// FK of one frame: `channels` holds channel_count() values (degrees, length units).
  /// G_j = G_parent · C_j E_j C_jᵀ;  p_j = p_parent + G_parent·o_j (× unit_mm), where o_j is offset_j
  /// with each axis that has a translation channel replaced by its value (BVH practice: a root's
  /// position channels are absolute, its OFFSET is the rest position; ASF: root `position` likewise).
  template <class Derived>
  const MocapPose<Scalar>& operator()(const Eigen::MatrixBase<Derived>& channels) {
    const MocapSkeleton& s = *s_;
    GKC_ASSERT(channels.size() == s.channel_count(), "MocapFk: channel vector has the wrong size");
    const Scalar unit = Scalar(s.unit_mm);
    for (int j = 0; j < s.size(); ++j) {
      const internal::FkJoint& p = plan_[j];
      Mat3 local = Mat3::Identity();
      for (int i = 0; i < p.nrot; ++i)
        local = local * internal::axis_rotation<Scalar>(p.rot[i], Scalar(channels(p.rot_row[i])));
      if (p.has_axis) local = axes_[j] * local * axes_[j].transpose();
      Vec3 off = offsets_.col(j);
      for (int a = 0; a < 3; ++a)
        if (p.trans_row[a] >= 0) off[a] = Scalar(channels(p.trans_row[a]));
      const int par = s.parents[j];
      if (par < 0) {
        pose_.rotations.template block<3, 3>(0, 3 * j) = local;
        pose_.origins.col(j) = off * unit;
      } else {
        const Mat3 gp = pose_.rotations.template block<3, 3>(0, 3 * par);
        pose_.rotations.template block<3, 3>(0, 3 * j) = gp * local;
        pose_.origins.col(j) = pose_.origins.col(par) + gp * off * unit;
      }
      pose_.ends.col(j) = s.has_end_site[j] ? Vec3(pose_.origins.col(j) + pose_.rotations.template block<3, 3>(0, 3 * j) *
                                                                              ends_.col(j) * unit)
                                            : Vec3(pose_.origins.col(j));
    }
    return pose_;
  }

  const MocapSkeleton& skeleton() const { return *s_; }

 private:
  const MocapSkeleton* s_;
  std::vector<internal::FkJoint> plan_;
  std::vector<Mat3> axes_;
  Eigen::Matrix<Scalar, 3, Eigen::Dynamic> offsets_, ends_;
  MocapPose<Scalar> pose_;
};

/// FK of one frame (allocates; use MocapFk in loops). Throws std::invalid_argument when the
/// skeleton is invalid or `channels` has the wrong length.
template <class Derived>
MocapPose<typename Derived::Scalar> forward_kinematics(const MocapSkeleton& skeleton,
                                                        const Eigen::MatrixBase<Derived>& channels) {
  if (channels.size() != skeleton.channel_count())
    throw std::invalid_argument("forward_kinematics: " + std::to_string(channels.size()) + " channel values for a skeleton with " +
                                std::to_string(skeleton.channel_count()) + " channels");
  MocapFk<typename Derived::Scalar> fk(skeleton);
  return fk(channels);
}

/// Joint origins of every frame in millimetres: (3·N) × frames, rows 3j..3j+2 = joint j.
/// `channels` is channel_count() × frames (a MocapMotion's matrix, any scalar).
template <class Derived>
Eigen::Matrix<typename Derived::Scalar, Eigen::Dynamic, Eigen::Dynamic> joint_positions(
    const MocapSkeleton& skeleton, const Eigen::MatrixBase<Derived>& channels) {
  using Scalar = typename Derived::Scalar;
  if (channels.rows() != skeleton.channel_count())
    throw std::invalid_argument("joint_positions: motion has " + std::to_string(channels.rows()) +
                                " channel rows, skeleton has " + std::to_string(skeleton.channel_count()));
  MocapFk<Scalar> fk(skeleton);
  const int n = skeleton.size();
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> out(3 * n, channels.cols());
  for (Eigen::Index f = 0; f < channels.cols(); ++f) {
    const auto& pose = fk(channels.col(f));
    out.col(f) = Eigen::Map<const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>>(pose.origins.data(), 3 * n);
  }
  return out;
}

/// joint_positions of a MocapMotion.
inline Eigen::MatrixXd joint_positions(const MocapSkeleton& skeleton, const MocapMotion& motion) {
  return joint_positions(skeleton, motion.channels);
}

}  // namespace gkc
