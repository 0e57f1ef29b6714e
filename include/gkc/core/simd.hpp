/// @file
/// The few SIMD primitives the many-pairs correlation loops are written in: Eigen packets plus
/// 2^x, 2/√x and c − a·b, tuned for AVX-512 (F + DQ: every AVX-512 CPU since Skylake-SP and Zen 4)
/// and portable everywhere else.
///
/// Why not Eigen's pexp/prsqrt alone: on AVX-512 Eigen's float pexp is ~19 instructions (range
/// clamps, floor, an integer exponent build) and its prsqrt carries special-case masks, which
/// together were half of the aniso–iso pair cost. Here 2^x is a degree-5 (float) / degree-11
/// (double) minimax polynomial on [−½, ½] and one `vscalefps`, which handles underflow to 0 and
/// overflow to ∞ exactly, and 2/√x is the hardware estimate plus Newton steps written so that no
/// extra multiply by ½ is needed. None of this needs -ffast-math; results are within a few ulp
/// (tested against std::exp2 / 1/std::sqrt). Other instruction sets fall back to Eigen's own
/// vectorised functions, so the same code is correct everywhere and only faster on AVX-512.
#pragma once

#include <Eigen/Core>
#include <limits>

namespace gkc {
namespace internal {

/// SIMD packet of Scalar, and the packet primitives the hot loops use.
template <class Scalar>
struct Simd {
  using P = typename Eigen::internal::packet_traits<Scalar>::type;
  static constexpr int size = Eigen::internal::unpacket_traits<P>::size;
  static P load(const Scalar* p) { return Eigen::internal::ploadu<P>(p); }
  static P set(Scalar x) { return Eigen::internal::pset1<P>(x); }
  static Scalar sum(const P& p) { return Eigen::internal::predux(p); }
};
using Eigen::internal::padd;
using Eigen::internal::pmadd;
using Eigen::internal::pmul;
using Eigen::internal::psub;

/// c − a·b (one fused instruction where the hardware has it).
template <class P>
P pnmadd(const P& a, const P& b, const P& c) {
  return psub(c, pmul(a, b));
}

/// 2/√x for positive finite normal x (the factor 2 falls out of the Newton step for free; callers fold
/// it into their constants). No special cases: x ≤ 0, ∞ or denormal give unspecified results.
template <class P>
P ptwo_rsqrt(const P& x) {
  using S = typename Eigen::internal::unpacket_traits<P>::type;
  return pmul(Eigen::internal::pset1<P>(S(2)), Eigen::internal::prsqrt(x));
}

/// 2^x, for any x: 0 below the smallest denormal, ∞ above the largest finite value, NaN stays NaN.
template <class P>
P pexp2(const P& x) {
  using S = typename Eigen::internal::unpacket_traits<P>::type;
  using Eigen::internal::pset1;
  // Eigen's pexp clamps its argument, so far below the denormal range it returns a tiny value
  // instead of 0; the select makes the fallback match the documented contract.
  const P r = Eigen::internal::pexp(pmul(x, pset1<P>(S(0.693147180559945309417232121458176568))));
  const P below = Eigen::internal::pcmp_lt(x, pset1<P>(S(std::numeric_limits<S>::min_exponent - std::numeric_limits<S>::digits - 1)));
  return Eigen::internal::pselect(below, pset1<P>(S(0)), r);
}

#if defined(EIGEN_VECTORIZE_AVX512) && defined(EIGEN_VECTORIZE_AVX512DQ)
// The maskz forms with an all-ones mask compile to the plain instructions; the unmasked
// intrinsics start from _mm512_undefined_*, which GCC 12 reports under -Wuninitialized in the
// caller's code (GCC bug 105593).
constexpr __mmask16 kAll16 = 0xFFFF;
constexpr __mmask8 kAll8 = 0xFF;
constexpr int kNearest = _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC;

template <>
inline Eigen::internal::Packet16f pnmadd(const Eigen::internal::Packet16f& a, const Eigen::internal::Packet16f& b,
                                         const Eigen::internal::Packet16f& c) {
  return _mm512_fnmadd_ps(a, b, c);
}
template <>
inline Eigen::internal::Packet8d pnmadd(const Eigen::internal::Packet8d& a, const Eigen::internal::Packet8d& b,
                                        const Eigen::internal::Packet8d& c) {
  return _mm512_fnmadd_pd(a, b, c);
}

// Newton's step for 1/√x from z ≈ 1/√x is z(3 − x z²)/2; dropping the /2 gives 2/√x in three
// instructions. rsqrt14 has 14 bits, so one step suffices in float and two in double.
template <>
inline Eigen::internal::Packet16f ptwo_rsqrt(const Eigen::internal::Packet16f& x) {
  const __m512 z = _mm512_maskz_rsqrt14_ps(kAll16, x);
  return _mm512_mul_ps(z, _mm512_fnmadd_ps(_mm512_mul_ps(x, z), z, _mm512_set1_ps(3.0f)));
}
template <>
inline Eigen::internal::Packet8d ptwo_rsqrt(const Eigen::internal::Packet8d& x) {
  const __m512d z0 = _mm512_maskz_rsqrt14_pd(kAll8, x);
  const __m512d y0 = _mm512_mul_pd(z0, _mm512_fnmadd_pd(_mm512_mul_pd(x, z0), z0, _mm512_set1_pd(3.0)));  // 2/√x, 28 bits
  const __m512d z1 = _mm512_mul_pd(y0, _mm512_set1_pd(0.5));
  return _mm512_mul_pd(z1, _mm512_fnmadd_pd(_mm512_mul_pd(x, z1), z1, _mm512_set1_pd(3.0)));
}

// 2^x = 2^f · 2^m with m = round(x) (vrndscale) and f = x − m ∈ [−½, ½] (vreduce, in parallel
// with m): a minimax polynomial for 2^f (relative error 7.5e-8 float, 3.1e-18 double, from a
// Remez exchange in 50-digit arithmetic), then vscalef for 2^m, which saturates to 0 / ∞
// correctly. vreduce returns f = 0 for x = ±∞, so 2^±∞ = ∞ / 0 needs no clamp; NaN stays NaN.
template <>
inline Eigen::internal::Packet16f pexp2(const Eigen::internal::Packet16f& x) {
  const __m512 m = _mm512_maskz_roundscale_ps(kAll16, x, kNearest), f = _mm512_maskz_reduce_ps(kAll16, x, kNearest);
  __m512 p = _mm512_set1_ps(1.3276472167819943e-3f);
  p = _mm512_fmadd_ps(p, f, _mm512_set1_ps(9.6755413310213911e-3f));
  p = _mm512_fmadd_ps(p, f, _mm512_set1_ps(5.5507132728753912e-2f));
  p = _mm512_fmadd_ps(p, f, _mm512_set1_ps(2.4022119723969178e-1f));
  p = _mm512_fmadd_ps(p, f, _mm512_set1_ps(6.9314696706526493e-1f));
  p = _mm512_fmadd_ps(p, f, _mm512_set1_ps(1.0000000716546416f));
  return _mm512_maskz_scalef_ps(kAll16, p, m);
}
template <>
inline Eigen::internal::Packet8d pexp2(const Eigen::internal::Packet8d& x) {
  const __m512d m = _mm512_maskz_roundscale_pd(kAll8, x, kNearest), f = _mm512_maskz_reduce_pd(kAll8, x, kNearest);
  static constexpr double c[12] = {9.9999999999999999710039719e-1, 6.9314718055994533046144437e-1,
                                   2.4022650695910156204590501e-1, 5.5504108664819921483031305e-2,
                                   9.6181291075883350833193046e-3, 1.3333558146789950322502831e-3,
                                   1.5403530462514613025645789e-4, 1.5252733489960804600147298e-5,
                                   1.3215433089594629036937112e-6, 1.0178198033328527661559618e-7,
                                   7.0741056262456593708462125e-9, 4.4352809446103361610554473e-10};
  __m512d p = _mm512_set1_pd(c[11]);
  for (int k = 10; k >= 0; --k) p = _mm512_fmadd_pd(p, f, _mm512_set1_pd(c[k]));
  return _mm512_maskz_scalef_pd(kAll8, p, m);
}
#endif

}  // namespace internal
}  // namespace gkc
