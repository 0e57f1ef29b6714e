// Test-only synthetic scenes for the pointcloud tests: a wall, a floor and ellipsoid blobs.
#pragma once

#include <gkc/pointcloud/point_cloud.hpp>
#include <random>

namespace gkc_test {

/// `n` points (camera frame, metres): 40% on a wall z = 3.5, 20% on a floor y = 1.2, the rest on
/// the front surfaces of three ellipsoids at z ≈ 2–2.8, all with 3 mm Gaussian noise. Fixed seed.
template <class Scalar>
gkc::Points3<Scalar> synthetic_scene(int n, unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(0, 1);
  std::normal_distribution<double> noise(0, 0.003);
  gkc::Points3<Scalar> p(3, n);
  const double c[3][3] = {{-0.4, 0.2, 2.0}, {0.3, -0.1, 2.4}, {0.0, 0.6, 2.8}};
  const double r[3][3] = {{0.15, 0.35, 0.12}, {0.2, 0.5, 0.15}, {0.25, 0.3, 0.2}};
  for (int i = 0; i < n; ++i) {
    const double t = uni(rng);
    double x, y, z;
    if (t < 0.4) {
      x = -1.5 + 3 * uni(rng);
      y = -1.2 + 2.4 * uni(rng);
      z = 3.5;
    } else if (t < 0.6) {
      x = -1.5 + 3 * uni(rng);
      y = 1.2;
      z = 1.0 + 2.5 * uni(rng);
    } else {
      const int b = int(3 * uni(rng)) % 3;
      // Front half of the ellipsoid surface: z = c - r_z sqrt(1 - a² - b²).
      double a, bb;
      do {
        a = 2 * uni(rng) - 1;
        bb = 2 * uni(rng) - 1;
      } while (a * a + bb * bb >= 1);
      x = c[b][0] + r[b][0] * a;
      y = c[b][1] + r[b][1] * bb;
      z = c[b][2] - r[b][2] * std::sqrt(1 - a * a - bb * bb);
    }
    p(0, i) = Scalar(x + noise(rng));
    p(1, i) = Scalar(y + noise(rng));
    p(2, i) = Scalar(z + noise(rng));
  }
  return p;
}

}  // namespace gkc_test
