// The SIMD primitives of the many-pairs loops (core/simd.hpp) against the C library: 2^x,
// 2/√x and c − a·b, over their whole range and at the special values. Built twice: in
// gkc_test_core (the portable Eigen fallback) and gkc_test_core_native (-march=native, the
// AVX-512 specialisations where the machine has them).
#include <catch2/catch.hpp>
#include <cmath>
#include <gkc/core/simd.hpp>
#include <limits>
#include <vector>

namespace {

template <class S>
std::vector<S> apply(const std::vector<S>& x, typename gkc::internal::Simd<S>::P (*f)(
                                                    const typename gkc::internal::Simd<S>::P&)) {
  using V = gkc::internal::Simd<S>;
  std::vector<S> in = x, out(x.size());
  while (in.size() % V::size) in.push_back(S(1));
  out.resize(in.size());
  for (std::size_t i = 0; i < in.size(); i += V::size)
    Eigen::internal::pstoreu(out.data() + i, f(V::load(in.data() + i)));
  out.resize(x.size());
  return out;
}

template <class S>
double ulps(S got, long double want) {
  const long double ulp = std::ldexp((long double)1, std::ilogb(S(want)) - std::numeric_limits<S>::digits + 1);
  return double(std::fabs((long double)got - want) / ulp);
}

}  // namespace

TEMPLATE_TEST_CASE("pexp2 is 2^x within a few ulp, 0 on underflow, inf on overflow", "[core][simd]", float, double) {
  using S = TestType;
  using L = std::numeric_limits<S>;
  std::vector<S> x;
  const S lo = S(L::min_exponent - 1), hi = S(L::max_exponent - 1);  // normal results only
  for (int i = 0; i <= 20000; ++i) x.push_back(lo + (hi - lo) * S(i) / S(20000));
  for (S f : {S(-0.5), S(-0.25), S(0), S(0.25), S(0.5), S(1e-7), S(-1e-7)}) x.push_back(f);
  const auto y = apply<S>(x, &gkc::internal::pexp2<typename gkc::internal::Simd<S>::P>);
  // AVX-512: minimax 2^f (≤ 0.7 ulp) times an exact scalef plus ≤ 5 roundings in Horner's
  // scheme → 4 ulp. The portable fallback forms x·ln2 first, whose rounding is amplified by
  // |x ln2| in the result: 4 + |x| ulp.
#if defined(EIGEN_VECTORIZE_AVX512)
  const auto bound = [](S) { return 4.0; };
#else
  const auto bound = [](S v) { return 4.0 + std::fabs(double(v)); };
#endif
  double worst = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double e = ulps<S>(y[i], std::exp2((long double)x[i]));
    worst = std::max(worst, e / bound(x[i]));
    if (e > bound(x[i])) FAIL_CHECK("2^" << x[i] << " = " << y[i] << ", " << e << " ulp");
  }
  INFO("worst error / bound " << worst);
  CHECK(worst <= 1.0);
  const auto special = apply<S>({-L::infinity(), S(-1e6), S(1e6), L::infinity(), L::quiet_NaN()},
                                &gkc::internal::pexp2<typename gkc::internal::Simd<S>::P>);
  CHECK(special[0] == S(0));
  CHECK(special[1] == S(0));
  CHECK(special[2] == L::infinity());
  CHECK(special[3] == L::infinity());
  CHECK(std::isnan(special[4]));
}

TEMPLATE_TEST_CASE("ptwo_rsqrt is 2/sqrt(x) within a few ulp over the normal range", "[core][simd]", float, double) {
  using S = TestType;
  using L = std::numeric_limits<S>;
  std::vector<S> x;
  // Log-uniform over every binade of normal numbers, 64 points per binade.
  for (int e = L::min_exponent; e < L::max_exponent - 1; ++e)
    for (int k = 0; k < 64; ++k) x.push_back(std::ldexp(S(1) + S(k) / S(64), e));
  const auto y = apply<S>(x, &gkc::internal::ptwo_rsqrt<typename gkc::internal::Simd<S>::P>);
  // One (float) or two (double) Newton steps from a 2^-14 estimate leave ~1.5·2^-28 relative
  // (float: below rounding; double: 2^-56), plus three roundings → 4 ulp.
  double worst = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double e = ulps<S>(y[i], 2 / std::sqrt((long double)x[i]));
    worst = std::max(worst, e);
    if (e > 4) FAIL_CHECK("2/sqrt(" << x[i] << ") = " << y[i] << ", " << e << " ulp");
  }
  INFO("worst " << worst << " ulp");
  CHECK(worst <= 4);
}

TEMPLATE_TEST_CASE("pnmadd is c - a*b to one rounding (fused) or two", "[core][simd]", float, double) {
  using S = TestType;
  using V = gkc::internal::Simd<S>;
  std::vector<S> a(V::size), b(V::size), c(V::size), out(V::size);
  for (int i = 0; i < V::size; ++i) a[i] = S(1.5 + i), b[i] = S(-0.25 * i + 1e-3), c[i] = S(3.0 - i * i);
  Eigen::internal::pstoreu(out.data(), gkc::internal::pnmadd(V::load(a.data()), V::load(b.data()), V::load(c.data())));
  for (int i = 0; i < V::size; ++i)
    CHECK(ulps<S>(out[i], (long double)c[i] - (long double)a[i] * (long double)b[i]) <= 1.0);
}
