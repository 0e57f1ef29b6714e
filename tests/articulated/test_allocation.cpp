// Counts heap allocations in the hot path: after a warm-up call, repeated forward kinematics,
// posing and AGKC value+gradient calls must not allocate beyond what the kernel-correlation core
// itself does on the same sets (measured here too, so that this test isolates this module).
#if !defined(__SANITIZE_ADDRESS__)
#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <gkc/articulated.hpp>
#include <new>
#include <cstddef>

#include "articulated/observations.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

// Eigen allocates with malloc, not operator new, so count at the malloc level: glibc lets a
// program interpose malloc/calloc/realloc and forward to __libc_* (free stays glibc's). Under
// AddressSanitizer, which owns malloc, this file compiles to nothing.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* malloc(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t m) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, m);
}
void* realloc(void* p, std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
}

namespace {
template <class F>
long allocations(F&& f) {
  g_allocations = 0;
  g_counting = true;
  f();
  g_counting = false;
  return g_allocations.load();
}
}  // namespace

TEST_CASE("forward/backward kinematics, posing and AGKC do not allocate once warm", "[articulated][allocation]") {
  const auto model = gkc::body_model<float>();
  const auto& sk = model.skeleton();
  gkc::PoseVector<float> theta = gkc::rest_pose(sk);
  theta[5] = 0.2f;
  const auto obs = gkc_test::sample_observation(model, theta, 700, 301);

  gkc::KinematicState<float> kin;
  std::vector<Eigen::Matrix3f> G_bar(std::size_t(sk.size()), Eigen::Matrix3f::Identity());
  std::vector<Eigen::Vector3f> p_bar(std::size_t(sk.size()), Eigen::Vector3f::Ones());
  gkc::PoseVector<float> J;
  gkc::forward_kinematics(sk, theta, kin, true);
  gkc::backward_kinematics(sk, kin, G_bar, p_bar, J);
  CHECK(allocations([&] {
          for (int k = 0; k < 5; ++k) {
            gkc::forward_kinematics(sk, theta, kin, true);
            gkc::backward_kinematics(sk, kin, G_bar, p_bar, J);
          }
        }) == 0);

  gkc::PosedModel<float> posed;
  gkc::pose_model(model, theta, posed);
  CHECK(allocations([&] { gkc::pose_model(model, theta, posed, true); }) == 0);

  // The core's own count on the same sets, with the same outputs requested.
  gkc::CorrelationWorkspace<float, 3> kws;
  gkc::MeansMatrix<float, 3> J_means;
  std::vector<Eigen::Matrix3f> J_cov;
  gkc::correlation(posed.anisotropic, obs, kws, {}, &J_means, &J_cov);
  const long core = allocations([&] { gkc::correlation(posed.anisotropic, obs, kws, {}, &J_means, &J_cov); });

  gkc::ArticulatedWorkspace<float> ws;
  gkc::articulated_correlation(model, theta, obs, ws, {}, &J);
  const long agkc = allocations([&] { gkc::articulated_correlation(model, theta, obs, ws, {}, &J); });
  INFO("kernel-correlation core allocates " << core << " times per call");
  CHECK(agkc == core);
}
#endif  // !__SANITIZE_ADDRESS__
