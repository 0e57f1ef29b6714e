/// @file
/// Joints and skeleton trees (§6.2, Fig. 6.2): parent, fixed offset, joint kind, name; validation.
///
/// Rest pose: every joint rotation is the identity, so at rest every segment frame is parallel
/// to the world frame and sits at the joint's rest position (the sum of the offsets from the
/// root). Lengths are in metres.
///
/// Pose-vector layout Θ (§7.4, "Θ = [t, r⁽¹⁾ … r⁽ᴸ⁾]"): joints are laid out in index order and
/// each joint owns a contiguous block of parameters:
/// - JointKind::root  — 7: global translation t (3, metres) then a quaternion r = [x, y, z, w];
/// - JointKind::ball  — 4: a quaternion r = [x, y, z, w] (3 DoF);
/// - JointKind::hinge — 2: [s, c], the two quaternion elements of a rotation about the joint's
///   fixed unit axis a, r = [s·a, c] (1 DoF, "controlled by two elements of a quaternion");
/// - JointKind::fixed — 0.
/// Only joint 0 may be a root joint, so a skeleton whose joint 0 is JointKind::root has
/// Θ = [t, r⁽⁰⁾, r⁽¹⁾, …] exactly as in the dissertation.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace gkc {

/// Kind of a joint; see the file comment for the parameters each owns.
enum class JointKind { fixed, hinge, ball, root };

/// Number of pose parameters a joint of this kind owns.
constexpr int parameter_count(JointKind kind) {
  return kind == JointKind::root ? 7 : kind == JointKind::ball ? 4 : kind == JointKind::hinge ? 2 : 0;
}

inline const char* joint_kind_name(JointKind kind) {
  switch (kind) {
    case JointKind::fixed: return "fixed";
    case JointKind::hinge: return "hinge";
    case JointKind::ball: return "ball";
    case JointKind::root: return "root";
  }
  return "?";
}

/// One joint and the segment it drives (joint l and segment S_l share the index, §6.2).
template <class Scalar>
struct Joint {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  std::string name;
  int parent = -1;                      ///< index of the parent joint, −1 for the root
  JointKind kind = JointKind::ball;
  Vector3 offset = Vector3::Zero();     ///< joint position in the parent's frame (metres); world position for the root at t = 0
  Vector3 axis = Vector3::UnitX();      ///< hinge axis in the parent's frame (unit; normalised on validation)
};

/// A kinematic tree (eq. 6.1): joints in an order where each parent comes before its children.
/// Invariants (established by the constructor and add_joint, which throw std::invalid_argument
/// naming the joint): exactly one root, at index 0; every other parent index is smaller than the
/// joint's own; names non-empty and unique; offsets finite; hinge axes finite and non-zero
/// (stored normalised); JointKind::root only at index 0.
template <class Scalar_>
class Skeleton {
 public:
  using Scalar = Scalar_;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using JointType = Joint<Scalar>;

  Skeleton() = default;
  /// Validates the whole tree; throws std::invalid_argument on the first problem.
  explicit Skeleton(std::vector<JointType> joints) {
    for (auto& j : joints) add_joint(std::move(j));
  }

  /// Appends a joint (its parent must already be present). Returns its index.
  int add_joint(JointType joint) {
    const int index = int(joints_.size());
    const std::string who = "Skeleton: joint " + std::to_string(index) + " '" + joint.name + "'";
    if (joint.name.empty()) throw std::invalid_argument("Skeleton: joint " + std::to_string(index) + " has an empty name");
    if (find(joint.name) >= 0) throw std::invalid_argument(who + ": duplicate name");
    if (index == 0) {
      if (joint.parent != -1) throw std::invalid_argument(who + ": the first joint must be the root (parent -1), got parent " + std::to_string(joint.parent));
    } else {
      if (joint.parent == -1) throw std::invalid_argument(who + ": a second root (only joint 0 may have parent -1)");
      if (joint.parent < 0 || joint.parent >= index)
        throw std::invalid_argument(who + ": parent index " + std::to_string(joint.parent) +
                                    " must name an earlier joint (parents before children)");
      if (joint.kind == JointKind::root) throw std::invalid_argument(who + ": kind 'root' is allowed only for joint 0");
    }
    if (!joint.offset.allFinite()) throw std::invalid_argument(who + ": offset is not finite");
    if (joint.kind == JointKind::hinge) {
      const Scalar n = joint.axis.norm();
      if (!joint.axis.allFinite() || !(n > Scalar(0))) throw std::invalid_argument(who + ": hinge axis is zero or not finite");
      joint.axis /= n;
    }
    offsets_.push_back(num_parameters_);
    num_parameters_ += parameter_count(joint.kind);
    depth_ = std::max(depth_, index == 0 ? 1 : depth_of(joint.parent) + 1);
    joints_.push_back(std::move(joint));
    return index;
  }
  /// Appends a joint under the joint named `parent` ("" for the root). Returns its index.
  int add_joint(const std::string& name, const std::string& parent, JointKind kind, const Vector3& offset,
                const Vector3& axis = Vector3::UnitX()) {
    int p = -1;
    if (!parent.empty()) {
      p = find(parent);
      if (p < 0) throw std::invalid_argument("Skeleton: joint '" + name + "': unknown parent '" + parent + "'");
    }
    return add_joint(JointType{name, p, kind, offset, axis});
  }

  int size() const { return int(joints_.size()); }
  bool empty() const { return joints_.empty(); }
  const JointType& joint(int i) const { return joints_[std::size_t(i)]; }
  const std::vector<JointType>& joints() const { return joints_; }
  int parent(int i) const { return joints_[std::size_t(i)].parent; }
  /// Length of Θ.
  int num_parameters() const { return num_parameters_; }
  /// Index of joint i's first parameter in Θ.
  int parameter_offset(int i) const { return offsets_[std::size_t(i)]; }
  /// Number of joints on the longest root-to-leaf chain (1 for a lone root).
  int depth() const { return depth_; }

  /// Index of the joint named `name`, or −1.
  int find(const std::string& name) const {
    for (std::size_t i = 0; i < joints_.size(); ++i)
      if (joints_[i].name == name) return int(i);
    return -1;
  }
  /// Index of the joint named `name`; throws std::invalid_argument if there is none.
  int index(const std::string& name) const {
    const int i = find(name);
    if (i < 0) throw std::invalid_argument("Skeleton: no joint named '" + name + "'");
    return i;
  }

  /// Rest-pose world position of joint i (sum of offsets from the root, t = 0).
  Vector3 rest_position(int i) const {
    Vector3 p = Vector3::Zero();
    for (int j = i; j >= 0; j = parent(j)) p += joints_[std::size_t(j)].offset;
    return p;
  }

  template <class NewScalar>
  Skeleton<NewScalar> cast() const {
    Skeleton<NewScalar> s;
    for (const auto& j : joints_)
      s.add_joint(Joint<NewScalar>{j.name, j.parent, j.kind, j.offset.template cast<NewScalar>(),
                                   j.axis.template cast<NewScalar>()});
    return s;
  }

 private:
  int depth_of(int i) const {
    int d = 0;
    for (int j = i; j >= 0; j = parent(j)) ++d;
    return d;
  }

  std::vector<JointType> joints_;
  std::vector<int> offsets_;
  int num_parameters_ = 0;
  int depth_ = 0;
};

using Skeletonf = Skeleton<float>;
using Skeletond = Skeleton<double>;

}  // namespace gkc
