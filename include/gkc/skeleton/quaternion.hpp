/// @file
/// Un-normalised quaternions as joint rotations (§7.4): rotation matrix and its derivatives.
///
/// Convention (as the dissertation's p = [x, y, z, w]ᵀ): a quaternion is a 4-vector r with the
/// vector part first and the scalar part last; identity = [0, 0, 0, 1]. The rotation is that of
/// the unit quaternion p = r/‖r‖ (Hamilton convention, R v = p v p*), so r and c·r (c ≠ 0) are
/// the same rotation. Derivatives are returned as four 3×3 matrices dR[j] = ∂R/∂r_j.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace gkc {

template <class Scalar>
using Quaternion4 = Eigen::Matrix<Scalar, 4, 1>;

namespace internal {
/// True if r is finite with 0 < ‖r‖ < ∞ (no allocation: the hot-path check).
template <class Scalar>
bool quaternion_ok(const Quaternion4<Scalar>& r, Scalar& norm) {
  norm = r.norm();
  return r.allFinite() && norm > Scalar(0) && std::isfinite(static_cast<double>(norm));
}
}  // namespace internal

/// Throws std::invalid_argument unless r is finite with ‖r‖ > 0; `what` names the caller's field
/// (e.g. "pose: joint 'elbow_l'"). Returns ‖r‖. Allocates only when it throws.
template <class Scalar>
Scalar check_quaternion(const Quaternion4<Scalar>& r, const char* what) {
  Scalar n;
  if (!internal::quaternion_ok(r, n)) {
    std::ostringstream os;
    os << what << ": quaternion [" << r[0] << ", " << r[1] << ", " << r[2] << ", " << r[3]
       << "] is zero or not finite (a rotation needs ||r|| > 0)";
    throw std::invalid_argument(os.str());
  }
  return n;
}

/// Rotation matrix of a unit quaternion p = [x, y, z, w] (the polynomial form; precondition ‖p‖ = 1):
/// R = [[1−2(y²+z²), 2(xy−zw), 2(xz+yw)], [2(xy+zw), 1−2(x²+z²), 2(yz−xw)], [2(xz−yw), 2(yz+xw), 1−2(x²+y²)]].
template <class Scalar>
Eigen::Matrix<Scalar, 3, 3> unit_quaternion_rotation(const Quaternion4<Scalar>& p) {
  const Scalar x = p[0], y = p[1], z = p[2], w = p[3];
  Eigen::Matrix<Scalar, 3, 3> R;
  R << 1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),  //
      2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),   //
      2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y);
  return R;
}

/// Eq. 7.19 and its three siblings: ∂R/∂p_m of the polynomial form above, m = x, y, z, w.
template <class Scalar>
std::array<Eigen::Matrix<Scalar, 3, 3>, 4> unit_quaternion_rotation_derivatives(const Quaternion4<Scalar>& p) {
  const Scalar x = 2 * p[0], y = 2 * p[1], z = 2 * p[2], w = 2 * p[3];  // doubled once
  std::array<Eigen::Matrix<Scalar, 3, 3>, 4> d;
  d[0] << 0, y, z, y, -2 * x, -w, z, w, -2 * x;   // ∂R/∂x (eq. 7.19)
  d[1] << -2 * y, x, w, x, 0, z, -w, z, -2 * y;   // ∂R/∂y
  d[2] << -2 * z, -w, x, w, -2 * z, y, x, y, 0;   // ∂R/∂z
  d[3] << 0, -z, y, z, 0, -x, -y, x, 0;           // ∂R/∂w
  return d;
}

/// Eq. 7.20 (corrected): ∂p_m/∂r_j = δ_mj/‖r‖ − r_m r_j/‖r‖³. The printed exponent 3/2 is a
/// typo: differentiating r_m (r·r)^{-1/2} gives −r_m r_j (r·r)^{-3/2} = −r_m r_j/‖r‖³, and only
/// this makes the Jacobian annihilate r (scaling r does not change p), which the tests check.
/// Returns the 4×4 matrix J with J(m, j) = ∂p_m/∂r_j. Throws on a zero or non-finite r.
template <class Scalar>
Eigen::Matrix<Scalar, 4, 4> normalisation_jacobian(const Quaternion4<Scalar>& r) {
  const Scalar n = check_quaternion(r, "normalisation_jacobian");
  return (Eigen::Matrix<Scalar, 4, 4>::Identity() - r * r.transpose() / (n * n)) / n;
}

/// R(r) for an un-normalised quaternion r (p = r/‖r‖). Throws std::invalid_argument on a zero or
/// non-finite r.
template <class Scalar>
Eigen::Matrix<Scalar, 3, 3> quaternion_rotation(const Quaternion4<Scalar>& r) {
  const Scalar n = check_quaternion(r, "quaternion_rotation");
  return unit_quaternion_rotation<Scalar>(r / n);
}

namespace internal {
/// R(r) and dR[j] = ∂R/∂r_j for ‖r‖ = n > 0 already checked. Eqs. 7.18–7.20 collapse to
/// ∂R/∂r_j = (∂R/∂p_j − 2 p_j (R − I))/‖r‖, because Σ_m p_m ∂R/∂p_m = 2(R − I) (R − I is a
/// homogeneous quadratic in p, Euler's theorem); 4 matrix updates instead of 16.
template <class Scalar>
void quaternion_rotation_and_derivatives(const Quaternion4<Scalar>& r, Scalar n, Eigen::Matrix<Scalar, 3, 3>& R,
                                         Eigen::Matrix<Scalar, 3, 3>* dR) {
  const Quaternion4<Scalar> p = r / n;
  R = unit_quaternion_rotation<Scalar>(p);
  const auto dp = unit_quaternion_rotation_derivatives<Scalar>(p);
  const Eigen::Matrix<Scalar, 3, 3> Rm = Scalar(2) * (R - Eigen::Matrix<Scalar, 3, 3>::Identity());
  const Scalar inv_n = Scalar(1) / n;
  for (int j = 0; j < 4; ++j) dR[j] = inv_n * (dp[std::size_t(j)] - p[j] * Rm);
}
}  // namespace internal

/// Rotation of an un-normalised quaternion and its derivatives with respect to the four
/// components (eqs. 7.18–7.20).
template <class Scalar>
struct QuaternionRotation {
  Eigen::Matrix<Scalar, 3, 3> R;                      ///< R(r/‖r‖)
  std::array<Eigen::Matrix<Scalar, 3, 3>, 4> dR;      ///< dR[j] = ∂R/∂r_j
};

/// Eqs. 7.18–7.20: R(r) and ∂R/∂r_j, j = 0..3. Throws std::invalid_argument on a zero or
/// non-finite r.
template <class Scalar>
QuaternionRotation<Scalar> quaternion_rotation_and_derivatives(const Quaternion4<Scalar>& r) {
  const Scalar n = check_quaternion(r, "quaternion_rotation_and_derivatives");
  QuaternionRotation<Scalar> out;
  internal::quaternion_rotation_and_derivatives(r, n, out.R, out.dR.data());
  return out;
}

/// The quaternion [sin(θ/2) a, cos(θ/2)] of a rotation by θ (radians) about the unit axis a
/// (precondition: ‖a‖ = 1).
template <class Scalar>
Quaternion4<Scalar> axis_angle_quaternion(const Eigen::Matrix<Scalar, 3, 1>& axis, Scalar angle) {
  Quaternion4<Scalar> q;
  q.template head<3>() = std::sin(angle / 2) * axis;
  q[3] = std::cos(angle / 2);
  return q;
}

using Quaternion4f = Quaternion4<float>;
using Quaternion4d = Quaternion4<double>;

}  // namespace gkc
