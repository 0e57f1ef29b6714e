/// @file
/// Portable seeded sampling for the renderer: the same numbers from a seed on every platform.
#pragma once

#include <cmath>
#include <random>

namespace gkc {
namespace render {
namespace internal {

/// Uniform double in [0, 1) from the top 53 bits of one mt19937_64 draw. Unlike
/// std::uniform_real_distribution this is identical on every standard library, so sequences are
/// reproducible from a seed everywhere (mt19937_64's output is fixed by the standard).
inline double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

/// Uniform double in [lo, hi).
inline double uniform(std::mt19937_64& rng, double lo, double hi) { return lo + (hi - lo) * uniform01(rng); }

/// Standard normal samples by the Box–Muller transform on uniform01 (portable, see above); keeps
/// the second sample of each pair.
class NormalSampler {
 public:
  double operator()(std::mt19937_64& rng) {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform01(rng);  // (0, 1]
    const double u2 = uniform01(rng);
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 6.283185307179586476925286766559 * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }

 private:
  double spare_ = 0;
  bool has_spare_ = false;
};

}  // namespace internal
}  // namespace render
}  // namespace gkc
