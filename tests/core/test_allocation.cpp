// The many-pairs correlation allocates nothing once its workspace and outputs have grown.
// Eigen allocates with malloc, not operator new, so this counts at the malloc level: glibc lets a
// program interpose malloc/calloc/realloc and forward to __libc_*. Under AddressSanitizer, which
// owns malloc, the file compiles to nothing.
#if !defined(__SANITIZE_ADDRESS__)
#include <catch2/catch.hpp>
#include <gkc/core.hpp>

#include <atomic>
#include <cstdlib>
#include <random>

namespace {
std::atomic<long> g_allocations{0};
}

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* malloc(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t m) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, m);
}
void* realloc(void* p, std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
}

TEMPLATE_TEST_CASE("repeated correlation calls do not allocate", "[core][set][allocation]", float, double) {
  using S = TestType;
  std::mt19937 rng(21);
  std::normal_distribution<S> N(0, 0.3f);
  gkc::AnisotropicSet<S, 3> a;
  for (int i = 0; i < 13; ++i)
    a.push_back(gkc::Anisotropic<S, 3>(Eigen::Matrix<S, 3, 1>(N(rng), N(rng), N(rng)),
                                       Eigen::Matrix<S, 3, 3>::Identity() * S(0.003 * (1 + i % 3))));
  gkc::IsotropicSet<S, 3> b;
  for (int j = 0; j < 1000; ++j)
    b.push_back(gkc::Isotropic<S, 3>(Eigen::Matrix<S, 3, 1>(N(rng), N(rng), N(rng)), S(0.0004 * (1 + j % 5))));
  gkc::CorrelationWorkspace<S, 3> ws;
  gkc::MeansMatrix<S, 3> J, Ji;
  std::vector<Eigen::Matrix<S, 3, 3>> JC;
  Eigen::Array<S, 1, Eigen::Dynamic> Jv;
  gkc::IsotropicSet<S, 3> ai = b;
  ai.means.conservativeResize(3, 13);
  ai.variances.conservativeResize(13);
  ai.weights.conservativeResize(13);
  gkc::CorrelationOptions<S> cut;
  cut.cutoff_exponent = 8;
  // Warm-up: the workspace and outputs grow here.
  gkc::correlation(a, b, ws, {}, &J, &JC);
  gkc::correlation(ai, b, ws, {}, &Ji, &Jv);
  gkc::correlation(a, a, ws, {}, &J);
  const long before = g_allocations.load();
  S sum = 0;
  for (int k = 0; k < 5; ++k) {
    a.means(0, 0) += S(0.01);
    sum += gkc::correlation(a, b, ws, {}, &J, &JC);
    sum += gkc::correlation(a, b, ws, cut, &J);
    sum += gkc::correlation(a, b, ws);
    sum += gkc::correlation(ai, b, ws, {}, &Ji, &Jv);
    sum += gkc::correlation(a, a, ws, {}, &J);
  }
  const long after = g_allocations.load();
  CHECK(after - before == 0);
  CHECK(sum > 0);
}
#endif
