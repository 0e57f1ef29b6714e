/// @file
/// Self-contained articulated rigs for the renderer (adult body, adult right hand): named joints,
/// bone offsets, attached capsules/ellipsoids, axis-angle poses and forward kinematics.
#pragma once

#include <gkc/render/scene.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace gkc {
namespace render {

/// What a rig describes; it selects the default camera and scene (sequence.hpp).
enum class RigKind { body, hand };

/// A capsule fixed in joint `joint`'s frame: end points a, b in that frame [m].
struct CapsuleAttachment {
  int joint;
  Eigen::Vector3d a, b;
  double radius;  ///< [m]
};

/// An ellipsoid fixed in joint `joint`'s frame: centre, principal axes (columns of `rotation`) and
/// semi-axes in that frame [m].
struct EllipsoidAttachment {
  int joint;
  Eigen::Vector3d centre;
  Eigen::Matrix3d rotation;
  Eigen::Vector3d radii;
};

/// A tree of joints with rigid surface pieces attached.
///
/// Frames and units. World frame: right-handed, metres, y up, the floor is the plane y = 0; at rest
/// the body faces +z with its left side towards +x (the hand: palm towards +z, fingers towards +y,
/// thumb towards +x — a right hand). Each joint j has a frame T_j; at rest every frame is parallel
/// to the world frame. With local rotations R_j (RigPose::rotations) the frames follow eq. 6.1,
/// \f$T_j = T_{par(j)} \,[I \mid o_j]\, R_j\f$, where o_j = offsets.col(j) is joint j's position in its
/// parent's frame; the root has \f$T_0 = [I \mid p]\,R_0\f$ with p = RigPose::root_position. A joint's
/// world position is the translation of T_j; R_j turns everything distal to joint j.
///
/// Joints whose names end in "_tip", "_toe" or "head_top" are end sites (no child; their rotation
/// has no visible effect). See adult_body_rig() and adult_hand_rig() for the joint lists.
struct BodyRig {
  RigKind kind = RigKind::body;
  std::vector<std::string> names;    ///< unique joint names
  std::vector<int> parents;          ///< parents[0] = −1 (root); parents[j] < j otherwise
  Eigen::Matrix3Xd offsets;          ///< column j: rest position in the parent's frame [m] (root: world)
  std::vector<CapsuleAttachment> capsules;
  std::vector<EllipsoidAttachment> ellipsoids;

  int size() const { return static_cast<int>(names.size()); }

  /// Index of the joint called `name`; throws std::invalid_argument naming it when absent.
  int index(const std::string& name) const {
    for (int j = 0; j < size(); ++j)
      if (names[j] == name) return j;
    throw std::invalid_argument("gkc::render::BodyRig: no joint named '" + name + "'");
  }

  /// Rest-pose (bone) length from joint j to its parent [m]; 0 for the root.
  double bone_length(int j) const { return parents[j] < 0 ? 0.0 : offsets.col(j).norm(); }

  /// Throws std::invalid_argument naming the joint or attachment unless: names unique and
  /// non-empty, sizes agree, parents[0] = −1 and 0 ≤ parents[j] < j, offsets finite, attachment
  /// joints in range, radii > 0, attachment rotations orthonormal.
  void validate() const {
    const int n = size();
    auto fail = [](const std::string& msg) { throw std::invalid_argument("gkc::render::BodyRig: " + msg); };
    if (n == 0) fail("has no joints");
    if (static_cast<int>(parents.size()) != n || offsets.cols() != n)
      fail("names, parents and offsets have different sizes");
    for (int j = 0; j < n; ++j) {
      if (names[j].empty()) fail("joint " + std::to_string(j) + " has an empty name");
      for (int k = 0; k < j; ++k)
        if (names[k] == names[j]) fail("joint name '" + names[j] + "' is used twice");
      if (j == 0 ? parents[j] != -1 : (parents[j] < 0 || parents[j] >= j))
        fail("joint '" + names[j] + "' has parent " + std::to_string(parents[j]) +
             (j == 0 ? " (the root must have -1)" : " (must be an earlier joint)"));
      if (!offsets.col(j).allFinite()) fail("joint '" + names[j] + "' has a non-finite offset");
    }
    for (std::size_t i = 0; i < capsules.size(); ++i) {
      const CapsuleAttachment& c = capsules[i];
      if (c.joint < 0 || c.joint >= n || !c.a.allFinite() || !c.b.allFinite() || !(c.radius > 0) ||
          !std::isfinite(c.radius))
        fail("capsule " + std::to_string(i) + " has a bad joint index, end point or radius");
    }
    for (std::size_t i = 0; i < ellipsoids.size(); ++i) {
      const EllipsoidAttachment& e = ellipsoids[i];
      if (e.joint < 0 || e.joint >= n || !e.centre.allFinite() || !(e.radii.array() > 0).all() ||
          !e.radii.allFinite() ||
          (e.rotation.transpose() * e.rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-9)
        fail("ellipsoid " + std::to_string(i) + " has a bad joint index, centre, radii or rotation");
    }
  }
};

/// A pose of a BodyRig: the root joint's world position [m] and each joint's local rotation R_j
/// as an axis-angle (rotation) vector, column j, in radians (direction = axis in the parent's
/// frame, norm = angle). The zero pose with root_position = offsets.col(0) is the rest pose.
struct RigPose {
  Eigen::Vector3d root_position = Eigen::Vector3d::Zero();
  Eigen::Matrix3Xd rotations;
};

/// The rest pose of `rig` (T-pose for the body, flat open hand).
inline RigPose rest_pose(const BodyRig& rig) {
  RigPose p;
  p.root_position = rig.offsets.col(0);
  p.rotations = Eigen::Matrix3Xd::Zero(3, rig.size());
  return p;
}

/// World frames of all joints: rotation of T_j (column-major 3×3 per column) and position [m].
struct RigFrames {
  Eigen::Matrix<double, 9, Eigen::Dynamic> rotations;
  Eigen::Matrix3Xd positions;

  Eigen::Matrix3d rotation(Eigen::Index j) const { return Eigen::Map<const Eigen::Matrix3d>(rotations.col(j).data()); }
};

namespace internal {

inline Eigen::Matrix3d rotation_from_vector(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-300) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

inline Eigen::Vector3d vector_from_rotation(const Eigen::Quaterniond& q) {
  const Eigen::AngleAxisd aa(q.normalized());
  return aa.angle() * aa.axis();
}

}  // namespace internal

/// Joint j's local rotation R_j of `pose` as a unit quaternion (for comparison with a
/// quaternion skeleton).
inline Eigen::Quaterniond local_rotation(const RigPose& pose, int j) {
  return Eigen::Quaterniond(internal::rotation_from_vector(pose.rotations.col(j)));
}

/// Forward kinematics (eq. 6.1 with axis-angle R_j): fills `out` with every joint's world frame.
/// Throws std::invalid_argument unless pose.rotations is 3 × rig.size() and finite.
inline void forward_kinematics(const BodyRig& rig, const RigPose& pose, RigFrames& out) {
  const int n = rig.size();
  if (pose.rotations.cols() != n || !pose.rotations.allFinite() || !pose.root_position.allFinite()) {
    std::ostringstream os;
    os << "gkc::render::forward_kinematics: pose has " << pose.rotations.cols() << " rotations for a rig of " << n
       << " joints, or a non-finite entry";
    throw std::invalid_argument(os.str());
  }
  out.rotations.resize(9, n);
  out.positions.resize(3, n);
  for (int j = 0; j < n; ++j) {
    const Eigen::Matrix3d local = internal::rotation_from_vector(pose.rotations.col(j));
    Eigen::Matrix3d world;
    if (rig.parents[j] < 0) {
      world = local;
      out.positions.col(j) = pose.root_position;
    } else {
      const Eigen::Matrix3d parent = out.rotation(rig.parents[j]);
      world = parent * local;
      out.positions.col(j) = out.positions.col(rig.parents[j]) + parent * rig.offsets.col(j);
    }
    Eigen::Map<Eigen::Matrix3d>(out.rotations.col(j).data()) = world;
  }
}

/// World joint positions [m], column j = joint j.
inline Eigen::Matrix3Xd joint_positions(const BodyRig& rig, const RigPose& pose) {
  RigFrames f;
  forward_kinematics(rig, pose, f);
  return f.positions;
}

/// Replaces the ellipsoids and capsules of `scene` by the rig's, posed by `frames` (planes are
/// left alone). Reuses the scene's storage: no allocation once it has held this rig.
inline void pose_rig_surfaces(const BodyRig& rig, const RigFrames& frames, Scene& scene) {
  const Eigen::Index nc = static_cast<Eigen::Index>(rig.capsules.size());
  const Eigen::Index ne = static_cast<Eigen::Index>(rig.ellipsoids.size());
  scene.capsules.a.resize(3, nc);
  scene.capsules.b.resize(3, nc);
  scene.capsules.radius.resize(nc);
  for (Eigen::Index i = 0; i < nc; ++i) {
    const CapsuleAttachment& c = rig.capsules[i];
    const Eigen::Matrix3d r = frames.rotation(c.joint);
    scene.capsules.a.col(i) = frames.positions.col(c.joint) + r * c.a;
    scene.capsules.b.col(i) = frames.positions.col(c.joint) + r * c.b;
    scene.capsules.radius(i) = c.radius;
  }
  scene.ellipsoids.centres.resize(3, ne);
  scene.ellipsoids.axes.resize(9, ne);
  scene.ellipsoids.radii.resize(3, ne);
  for (Eigen::Index i = 0; i < ne; ++i) {
    const EllipsoidAttachment& e = rig.ellipsoids[i];
    const Eigen::Matrix3d r = frames.rotation(e.joint);
    scene.ellipsoids.centres.col(i) = frames.positions.col(e.joint) + r * e.centre;
    Eigen::Map<Eigen::Matrix3d>(scene.ellipsoids.axes.col(i).data()) = r * e.rotation;
    scene.ellipsoids.radii.col(i) = e.radii;
  }
}

/// Lowest world height (y) of the rig's posed surface [m]: exact for capsules (min end height −
/// radius) and ellipsoids (centre height − vertical half-extent).
inline double lowest_surface_height(const BodyRig& rig, const RigFrames& frames) {
  double low = std::numeric_limits<double>::infinity();
  for (const CapsuleAttachment& c : rig.capsules) {
    const Eigen::Matrix3d r = frames.rotation(c.joint);
    const Eigen::Vector3d p = frames.positions.col(c.joint);
    low = std::min(low, std::min((p + r * c.a).y(), (p + r * c.b).y()) - c.radius);
  }
  for (const EllipsoidAttachment& e : rig.ellipsoids) {
    const Eigen::Matrix3d r = frames.rotation(e.joint) * e.rotation;
    const double half = (r.row(1).transpose().cwiseProduct(e.radii)).norm();
    low = std::min(low, (frames.positions.col(e.joint) + frames.rotation(e.joint) * e.centre).y() - half);
  }
  return low;
}

namespace internal {

inline void add_joint(BodyRig& rig, const std::string& name, const std::string& parent, const Eigen::Vector3d& offset) {
  rig.names.push_back(name);
  rig.parents.push_back(parent.empty() ? -1 : rig.index(parent));
  rig.offsets.conservativeResize(3, rig.size());
  rig.offsets.col(rig.size() - 1) = offset;
}

inline void add_capsule_to(BodyRig& rig, const std::string& joint, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                           double radius) {
  rig.capsules.push_back({rig.index(joint), a, b, radius});
}

inline void add_ellipsoid_to(BodyRig& rig, const std::string& joint, const Eigen::Vector3d& centre,
                             const Eigen::Vector3d& radii) {
  rig.ellipsoids.push_back({rig.index(joint), centre, Eigen::Matrix3d::Identity(), radii});
}

}  // namespace internal

/// An adult body of the given stature [m] (default 1.75; all lengths scale with it), 21 joints:
///
///  0 pelvis (root, between the hip joints, 0.98 m high at rest), 1 spine (lower thorax),
///  2 neck (base), 3 head (top of the neck), 4 head_top (end site, vertex of the skull),
///  5 left_shoulder, 6 left_elbow, 7 left_wrist, 8 left_hand_tip (end site),
///  9 right_shoulder, 10 right_elbow, 11 right_wrist, 12 right_hand_tip (end site),
/// 13 left_hip, 14 left_knee, 15 left_ankle, 16 left_toe (end site),
/// 17 right_hip, 18 right_knee, 19 right_ankle, 20 right_toe (end site).
///
/// Rest pose: T-pose, arms horizontal along ±x with palms down, facing +z, soles on y = 0.
/// Segment lengths (1.75 m): upper arm 0.30, forearm 0.25, hand 0.18, thigh 0.43, shank 0.42,
/// shoulder breadth 0.38, hip-joint spacing 0.18 (Winter's anthropometric fractions, rounded).
/// Surface: ellipsoids for pelvis, thorax, head and hands; capsules for shoulder girdle, neck and
/// limb segments; the foot is a capsule whose underside touches y = 0 at rest.
/// The dissertation's 10-joint model (§6.2) maps to pelvis, spine/neck, and the shoulders, elbows,
/// hips and knees.
inline BodyRig adult_body_rig(double stature_m = 1.75) {
  if (!(stature_m > 0.5 && stature_m < 2.5)) {
    std::ostringstream os;
    os << "gkc::render::adult_body_rig: stature_m = " << stature_m << " must be in (0.5, 2.5) m";
    throw std::invalid_argument(os.str());
  }
  const double s = stature_m / 1.75;
  using V = Eigen::Vector3d;
  BodyRig rig;
  rig.kind = RigKind::body;
  using internal::add_joint;
  add_joint(rig, "pelvis", "", s * V(0, 0.98, 0));
  add_joint(rig, "spine", "pelvis", s * V(0, 0.20, 0));
  add_joint(rig, "neck", "spine", s * V(0, 0.27, 0));
  add_joint(rig, "head", "neck", s * V(0, 0.10, 0));
  add_joint(rig, "head_top", "head", s * V(0, 0.20, 0));
  for (int side = 0; side < 2; ++side) {
    const std::string p = side == 0 ? "left_" : "right_";
    const double x = side == 0 ? 1.0 : -1.0;
    add_joint(rig, p + "shoulder", "spine", s * V(x * 0.19, 0.25, 0));
    add_joint(rig, p + "elbow", p + "shoulder", s * V(x * 0.30, 0, 0));
    add_joint(rig, p + "wrist", p + "elbow", s * V(x * 0.25, 0, 0));
    add_joint(rig, p + "hand_tip", p + "wrist", s * V(x * 0.18, 0, 0));
  }
  for (int side = 0; side < 2; ++side) {
    const std::string p = side == 0 ? "left_" : "right_";
    const double x = side == 0 ? 1.0 : -1.0;
    add_joint(rig, p + "hip", "pelvis", s * V(x * 0.09, -0.05, 0));
    add_joint(rig, p + "knee", p + "hip", s * V(0, -0.43, 0));
    add_joint(rig, p + "ankle", p + "knee", s * V(0, -0.42, 0));
    add_joint(rig, p + "toe", p + "ankle", s * V(0, -0.05, 0.14));
  }
  using internal::add_capsule_to;
  using internal::add_ellipsoid_to;
  add_ellipsoid_to(rig, "pelvis", s * V(0, 0, 0), s * V(0.165, 0.12, 0.11));
  add_ellipsoid_to(rig, "spine", s * V(0, 0.12, 0), s * V(0.17, 0.21, 0.11));
  add_capsule_to(rig, "spine", s * V(-0.16, 0.24, 0), s * V(0.16, 0.24, 0), s * 0.06);
  add_capsule_to(rig, "neck", V::Zero(), s * V(0, 0.08, 0), s * 0.055);
  add_ellipsoid_to(rig, "head", s * V(0, 0.10, 0.015), s * V(0.078, 0.11, 0.095));
  for (int side = 0; side < 2; ++side) {
    const std::string p = side == 0 ? "left_" : "right_";
    const double x = side == 0 ? 1.0 : -1.0;
    add_capsule_to(rig, p + "shoulder", V::Zero(), s * V(x * 0.30, 0, 0), s * 0.05);
    add_capsule_to(rig, p + "elbow", V::Zero(), s * V(x * 0.25, 0, 0), s * 0.04);
    add_ellipsoid_to(rig, p + "wrist", s * V(x * 0.09, 0, 0), s * V(0.09, 0.022, 0.045));
    add_capsule_to(rig, p + "hip", V::Zero(), s * V(0, -0.43, 0), s * 0.075);
    add_capsule_to(rig, p + "knee", V::Zero(), s * V(0, -0.42, 0), s * 0.055);
    add_capsule_to(rig, p + "ankle", s * V(0, -0.045, -0.05), s * V(0, -0.045, 0.13), s * 0.035);
  }
  rig.validate();
  return rig;
}

/// An adult right hand (scale 1 ≈ 0.19 m from wrist to middle fingertip), 21 joints:
///
///  0 wrist (root, at the world origin at rest);
///  1 thumb_cmc, 2 thumb_mcp, 3 thumb_ip, 4 thumb_tip (end site);
///  5 index_mcp, 6 index_pip, 7 index_dip, 8 index_tip (end site); likewise 9–12 middle_*,
/// 13–16 ring_*, 17–20 little_*.
///
/// Rest pose: flat open hand, palm facing +z, fingers along +y, thumb towards +x. Flexion of the
/// fingers is a positive rotation about the joint's x axis (fingertips move towards +z, the palm
/// side); following §6.2 the wrist, CMC and MCP joints are meant to rotate freely (3 DoF) and
/// PIP/DIP/IP joints about one flexion axis only (1 DoF; x for the fingers, the in-palm-plane
/// normal of the thumb for the thumb). Surface: an ellipsoid palm, a knuckle capsule, a 3 cm wrist
/// stub (the forearm cut off, as hand datasets segment it with a wristband) and one capsule per
/// phalanx.
inline BodyRig adult_hand_rig(double scale = 1.0) {
  if (!(scale > 0.3 && scale < 3)) {
    std::ostringstream os;
    os << "gkc::render::adult_hand_rig: scale = " << scale << " must be in (0.3, 3)";
    throw std::invalid_argument(os.str());
  }
  const double s = scale;
  using V = Eigen::Vector3d;
  using internal::add_joint;
  BodyRig rig;
  rig.kind = RigKind::hand;
  add_joint(rig, "wrist", "", V::Zero());
  // Thumb: metacarpal, proximal and distal phalanges leaning out towards +x.
  const V thumb_dir_1 = V(0.6, 0.8, 0), thumb_dir_2 = V(0.45, 0.893, 0).normalized();
  add_joint(rig, "thumb_cmc", "wrist", s * V(0.025, 0.020, 0.008));
  add_joint(rig, "thumb_mcp", "thumb_cmc", s * 0.045 * thumb_dir_1);
  add_joint(rig, "thumb_ip", "thumb_mcp", s * 0.032 * thumb_dir_2);
  add_joint(rig, "thumb_tip", "thumb_ip", s * 0.028 * thumb_dir_2);
  struct Finger {
    const char* name;
    double x, y, proximal, middle, distal, radius;
  };
  const Finger fingers[4] = {{"index", 0.025, 0.095, 0.045, 0.026, 0.022, 0.0095},
                             {"middle", 0.003, 0.097, 0.050, 0.030, 0.024, 0.0095},
                             {"ring", -0.018, 0.090, 0.047, 0.029, 0.023, 0.009},
                             {"little", -0.036, 0.080, 0.037, 0.021, 0.020, 0.008}};
  for (const Finger& f : fingers) {
    const std::string n = f.name;
    add_joint(rig, n + "_mcp", "wrist", s * V(f.x, f.y, 0));
    add_joint(rig, n + "_pip", n + "_mcp", s * V(0, f.proximal, 0));
    add_joint(rig, n + "_dip", n + "_pip", s * V(0, f.middle, 0));
    add_joint(rig, n + "_tip", n + "_dip", s * V(0, f.distal, 0));
  }
  using internal::add_capsule_to;
  using internal::add_ellipsoid_to;
  add_ellipsoid_to(rig, "wrist", s * V(-0.005, 0.05, 0), s * V(0.045, 0.052, 0.016));
  add_capsule_to(rig, "wrist", s * V(-0.036, 0.080, 0), s * V(0.025, 0.095, 0), s * 0.012);
  add_capsule_to(rig, "wrist", s * V(0, -0.03, 0), V::Zero(), s * 0.025);  // wrist, cut as by a wristband
  add_capsule_to(rig, "thumb_cmc", V::Zero(), s * 0.045 * thumb_dir_1, s * 0.014);
  add_capsule_to(rig, "thumb_mcp", V::Zero(), s * 0.032 * thumb_dir_2, s * 0.011);
  add_capsule_to(rig, "thumb_ip", V::Zero(), s * 0.028 * thumb_dir_2, s * 0.0095);
  for (const Finger& f : fingers) {
    const std::string n = f.name;
    add_capsule_to(rig, n + "_mcp", V::Zero(), s * V(0, f.proximal, 0), s * f.radius);
    add_capsule_to(rig, n + "_pip", V::Zero(), s * V(0, f.middle, 0), s * 0.9 * f.radius);
    add_capsule_to(rig, n + "_dip", V::Zero(), s * V(0, f.distal, 0), s * 0.8 * f.radius);
  }
  rig.validate();
  return rig;
}

}  // namespace render
}  // namespace gkc
