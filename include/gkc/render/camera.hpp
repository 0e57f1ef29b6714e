/// @file
/// Pinhole depth camera for the synthetic renderer: intrinsics, pose, presets, pixel rays.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>

namespace gkc {
namespace render {

/// A depth frame as a camera delivers it: rows = image rows v (height), columns = image columns u
/// (width), row-major, depth along the optical axis in millimetres, 0 = invalid / no return.
using DepthImage = Eigen::Matrix<std::uint16_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// An exact (noise-free) depth frame in metres, same layout as DepthImage; 0 = the ray hits nothing.
using DepthImageMetres = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Pinhole intrinsics in pixels. Pixel (u, v) is column u ∈ [0, width), row v ∈ [0, height);
/// its centre lies at integer coordinates, so the ray through pixel (u, v) has camera-frame
/// direction \f$((u - c_x)/f_x,\ (v - c_y)/f_y,\ 1)\f$ and a point at depth z back-projects to
/// \f$X = (u - c_x) z / f_x,\ Y = (v - c_y) z / f_y,\ Z = z\f$ (the usual depth-camera convention).
/// No lens distortion.
struct Intrinsics {
  int width = 176;    ///< image columns; default 176 (SMMC-10's SwissRanger ToF camera)
  int height = 144;   ///< image rows; default 144
  double fx = 223.0;  ///< focal length along u [pixels]; default 223 (≈ 43.5° horizontal FOV at 176 px)
  double fy = 223.0;  ///< focal length along v [pixels]; default 223 (square pixels)
  double cx = 87.5;   ///< principal point column [pixels]; default (width − 1)/2
  double cy = 71.5;   ///< principal point row [pixels]; default (height − 1)/2

  /// Throws std::invalid_argument naming the field unless width, height > 0 (and ≤ 16384) and
  /// fx, fy > 0, cx, cy finite.
  void validate() const {
    auto fail = [](const std::string& field, double value, const char* rule) {
      std::ostringstream os;
      os << "gkc::render::Intrinsics: " << field << " = " << value << " " << rule;
      throw std::invalid_argument(os.str());
    };
    if (width <= 0 || width > 16384) fail("width", width, "must be in [1, 16384]");
    if (height <= 0 || height > 16384) fail("height", height, "must be in [1, 16384]");
    if (!(fx > 0) || !std::isfinite(fx)) fail("fx", fx, "must be finite and > 0");
    if (!(fy > 0) || !std::isfinite(fy)) fail("fy", fy, "must be finite and > 0");
    if (!std::isfinite(cx)) fail("cx", cx, "must be finite");
    if (!std::isfinite(cy)) fail("cy", cy, "must be finite");
  }

  /// Camera-frame ray direction through pixel (u, v), scaled so that its z component is 1: a
  /// point t·direction has depth t.
  Eigen::Vector3d ray(double u, double v) const { return {(u - cx) / fx, (v - cy) / fy, 1.0}; }
};

/// Intrinsics of a given resolution with square pixels, the principal point at the image centre
/// and the given horizontal field of view (degrees, in (0, 180)).
inline Intrinsics intrinsics_from_fov(int width, int height, double horizontal_fov_deg) {
  if (!(horizontal_fov_deg > 0 && horizontal_fov_deg < 180)) {
    std::ostringstream os;
    os << "gkc::render::intrinsics_from_fov: horizontal_fov_deg = " << horizontal_fov_deg
       << " must be in (0, 180)";
    throw std::invalid_argument(os.str());
  }
  Intrinsics k;
  k.width = width;
  k.height = height;
  k.cx = 0.5 * (width - 1);
  k.cy = 0.5 * (height - 1);
  k.fx = k.fy = 0.5 * width / std::tan(0.5 * horizontal_fov_deg * 3.14159265358979323846 / 180.0);
  k.validate();
  return k;
}

/// 176×144, fx = fy = 223 px (≈ 43.5° × 35.8°): the SwissRanger time-of-flight camera of SMMC-10
/// (§7.6.1). This is also Intrinsics{}.
inline Intrinsics smmc10_tof_intrinsics() { return Intrinsics{}; }

/// 320×240, fx = fy = 285 px (≈ 58.6° horizontal): Kinect v1 depth at half resolution.
inline Intrinsics qvga_intrinsics() { return Intrinsics{320, 240, 285.0, 285.0, 159.5, 119.5}; }

/// 512×424, fx = fy = 365.5 px, (cx, cy) = (255.5, 211.5) (≈ 70° × 60°): Kinect v2 depth.
inline Intrinsics kinect_v2_intrinsics() { return Intrinsics{512, 424, 365.5, 365.5, 255.5, 211.5}; }

/// A posed pinhole camera. Camera frame: x right, y down, z forward along the optical axis
/// (metres). world_from_camera maps camera-frame points to world points (metres); it must be a
/// rigid motion (orthonormal rotation with determinant +1).
struct Camera {
  Intrinsics intrinsics;                                           ///< default smmc10_tof_intrinsics()
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();  ///< default identity

  /// Throws std::invalid_argument unless the intrinsics are valid and world_from_camera is a
  /// finite rigid motion (‖RᵀR − I‖ ≤ 1e-9, det R > 0).
  void validate() const {
    intrinsics.validate();
    const Eigen::Matrix3d r = world_from_camera.linear();
    if (!world_from_camera.matrix().allFinite())
      throw std::invalid_argument("gkc::render::Camera: world_from_camera is not finite");
    const double err = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (err > 1e-9 || r.determinant() <= 0) {
      std::ostringstream os;
      os << "gkc::render::Camera: world_from_camera rotation is not a proper rotation (|R^T R - I| = "
         << err << ", det = " << r.determinant() << ")";
      throw std::invalid_argument(os.str());
    }
  }

  /// Camera centre in world coordinates [m].
  Eigen::Vector3d centre() const { return world_from_camera.translation(); }

  /// Camera-frame coordinates of a world point [m].
  Eigen::Vector3d to_camera(const Eigen::Vector3d& world) const {
    return world_from_camera.linear().transpose() * (world - world_from_camera.translation());
  }

  /// Pixel coordinates (u, v) of a camera-frame point with z > 0.
  Eigen::Vector2d project(const Eigen::Vector3d& camera_point) const {
    return {intrinsics.fx * camera_point.x() / camera_point.z() + intrinsics.cx,
            intrinsics.fy * camera_point.y() / camera_point.z() + intrinsics.cy};
  }
};

/// A camera at `eye` looking at `target`, with image "up" (−y of the camera) as close to `up` as
/// possible. Throws std::invalid_argument when eye == target or the view direction is parallel
/// to up.
inline Camera look_at(const Intrinsics& intrinsics, const Eigen::Vector3d& eye,
                      const Eigen::Vector3d& target, const Eigen::Vector3d& up = Eigen::Vector3d::UnitY()) {
  intrinsics.validate();
  const Eigen::Vector3d forward = target - eye;
  if (!eye.allFinite() || !target.allFinite() || !up.allFinite() || forward.norm() < 1e-12)
    throw std::invalid_argument("gkc::render::look_at: eye and target must be finite and distinct");
  const Eigen::Vector3d z = forward.normalized();
  Eigen::Vector3d x = z.cross(up);
  if (x.norm() < 1e-9 * up.norm() || up.norm() == 0)
    throw std::invalid_argument("gkc::render::look_at: view direction is parallel to up");
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);  // image down
  Camera camera;
  camera.intrinsics = intrinsics;
  camera.world_from_camera.linear().col(0) = x;
  camera.world_from_camera.linear().col(1) = y;
  camera.world_from_camera.linear().col(2) = z;
  camera.world_from_camera.translation() = eye;
  return camera;
}

}  // namespace render
}  // namespace gkc
