/// @file
/// Synthetic depth sequences: a Motion rendered frame by frame into a noisy depth camera, with
/// ground-truth joint positions (the built-in data of issue 4).
#pragma once

#include <gkc/render/camera.hpp>
#include <gkc/render/motion.hpp>
#include <gkc/render/noise.hpp>
#include <gkc/render/raycast.hpp>
#include <gkc/render/rig.hpp>
#include <gkc/render/scene.hpp>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace gkc {
namespace render {

/// The static surroundings (world frame of BodyRig, metres).
struct SceneOptions {
  bool floor = true;            ///< the plane y = 0; default on
  bool back_wall = true;        ///< the plane z = back_wall_z_m; default on
  double back_wall_z_m = -2.0;  ///< [m]; default −2 (2 m behind the body's rest position)

  void validate() const {
    if (!std::isfinite(back_wall_z_m)) throw std::invalid_argument("gkc::render::SceneOptions: back_wall_z_m is not finite");
  }
};

/// How a Motion is turned into depth frames.
struct SequenceOptions {
  Camera camera;                ///< default: default_camera(RigKind::body)
  NoiseModel noise;             ///< default NoiseModel{}
  SceneOptions scene;           ///< default SceneOptions{}
  std::uint64_t noise_seed = 1; ///< seed of the per-pixel noise; default 1

  SequenceOptions();
  void validate() const {
    camera.validate();
    noise.validate();
    scene.validate();
  }
};

/// Default camera for a rig: body — 1.0 m high, 4.5 m in front of the body (+z), looking at
/// (0, 0.9, 0), so a 1.75 m person walking ±1 m stays in a 176×144 ToF view; hand — 0.5 m in front
/// of the palm, looking at (0, 0.07, 0).
inline Camera default_camera(RigKind kind, const Intrinsics& intrinsics = smmc10_tof_intrinsics()) {
  if (kind == RigKind::hand) return look_at(intrinsics, {0, 0.07, 0.5}, {0, 0.07, 0});
  return look_at(intrinsics, {0, 1.0, 4.5}, {0, 0.9, 0});
}

inline SequenceOptions::SequenceOptions() : camera(default_camera(RigKind::body)) {}

/// Default options for a rig: its default_camera with the given intrinsics, default noise; the
/// hand has no floor and a wall 0.35 m behind it.
inline SequenceOptions default_sequence_options(RigKind kind, const Intrinsics& intrinsics = smmc10_tof_intrinsics()) {
  SequenceOptions o;
  o.camera = default_camera(kind, intrinsics);
  if (kind == RigKind::hand) {
    o.scene.floor = false;
    o.scene.back_wall_z_m = -0.35;
  }
  return o;
}

/// Rendered frames with their ground truth. frames[f] is the depth image of motion frame f
/// (DepthImage: millimetres along the optical axis, 0 = invalid); joints[f] holds every joint's
/// world position (3 × joint_names.size(), metres, BodyRig's world frame: y up, floor y = 0);
/// camera maps camera-frame points to that world frame.
struct DepthSequence {
  std::vector<DepthImage> frames;
  std::vector<Eigen::Matrix3Xd> joints;
  Camera camera;
  std::vector<std::string> joint_names;
  std::vector<int> joint_parents;
  double fps = 30;

  int size() const { return static_cast<int>(frames.size()); }

  /// Joint positions of frame f in the camera frame (x right, y down, z forward; metres).
  Eigen::Matrix3Xd joints_in_camera(int f) const {
    const Eigen::Matrix3d rt = camera.world_from_camera.linear().transpose();
    return rt * (joints.at(f).colwise() - camera.world_from_camera.translation());
  }
};

/// The scene of one posed frame: the rig's surfaces plus the floor / back wall of `options`
/// (reusing the scene's storage, so rendering a sequence allocates nothing per frame).
inline void build_scene(const BodyRig& rig, const RigFrames& frames, const SceneOptions& options, Scene& scene) {
  options.validate();
  pose_rig_surfaces(rig, frames, scene);
  const Eigen::Index n = (options.floor ? 1 : 0) + (options.back_wall ? 1 : 0);
  scene.planes.normals.resize(3, n);
  scene.planes.offsets.resize(n);
  Eigen::Index i = 0;
  if (options.floor) {
    scene.planes.normals.col(i) = Eigen::Vector3d::UnitY();  // y = 0
    scene.planes.offsets(i++) = 0.0;
  }
  if (options.back_wall) {
    scene.planes.normals.col(i) = Eigen::Vector3d::UnitZ();  // z = back_wall_z_m
    scene.planes.offsets(i++) = options.back_wall_z_m;
  }
}

/// Renders every frame of `motion` (noise drawn from options.noise_seed, frame after frame).
/// Throws std::invalid_argument when the options are invalid or the motion is empty.
inline DepthSequence render_sequence(const Motion& motion, const SequenceOptions& options) {
  options.validate();
  if (motion.frames() < 1) throw std::invalid_argument("gkc::render::render_sequence: the motion has no frames");
  DepthSequence seq;
  seq.camera = options.camera;
  seq.joint_names = motion.rig.names;
  seq.joint_parents = motion.rig.parents;
  seq.fps = motion.fps;
  seq.frames.resize(motion.frames());
  seq.joints = motion.joint_positions;
  std::mt19937_64 rng(options.noise_seed);
  RigFrames fk;
  Scene scene;
  DepthImageMetres exact;
  for (int f = 0; f < motion.frames(); ++f) {
    forward_kinematics(motion.rig, motion.poses[f], fk);
    build_scene(motion.rig, fk, options.scene, scene);
    render_depth(scene, options.camera, options.noise, rng, seq.frames[f], exact);
  }
  return seq;
}

/// One call from a motion kind to a depth sequence: procedural_motion(kind, frames, seed) on the
/// default rig, rendered with default_sequence_options(rig kind, intrinsics) and noise seed
/// `seed + 1`.
inline DepthSequence make_depth_sequence(MotionKind kind, int frames, std::uint64_t seed,
                                         const Intrinsics& intrinsics = smmc10_tof_intrinsics()) {
  const Motion motion = procedural_motion(kind, frames, seed);
  SequenceOptions options = default_sequence_options(rig_kind(kind), intrinsics);
  options.noise_seed = seed + 1;
  return render_sequence(motion, options);
}

}  // namespace render
}  // namespace gkc
