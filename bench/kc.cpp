// Kernel-correlation throughput: value + gradient of a 13-kernel template against N observations,
// the fast path (kc/...) and the naive per-pair-inverse reference (kc_naive/...) in one binary.
#include <benchmark/benchmark.h>

#include <gkc/core.hpp>
#include <gkc/testing/naive_correlation.hpp>
#include <random>

namespace {

constexpr int kTemplate = 13;  // the body model of §6.2

template <class S>
Eigen::Matrix<S, 3, 3> random_covariance(std::mt19937& rng) {
  std::normal_distribution<double> N(0, 1);
  Eigen::Matrix3d A;
  for (int i = 0; i < 9; ++i) A(i) = N(rng);
  Eigen::Matrix3d Q = Eigen::HouseholderQR<Eigen::Matrix3d>(A).householderQ();
  std::uniform_real_distribution<double> U(0.02, 0.12);  // σ from 2 to 12 cm
  Eigen::Vector3d sd(U(rng), U(rng), U(rng));
  Eigen::Matrix3d C = Q * sd.array().square().matrix().asDiagonal() * Q.transpose();
  return (0.5 * (C + C.transpose())).cast<S>();
}

template <class S>
Eigen::Matrix<S, 3, 1> random_point(std::mt19937& rng) {
  std::normal_distribution<double> N(0, 0.4);
  return Eigen::Vector3d(N(rng), N(rng), N(rng)).cast<S>();
}

template <class S>
gkc::AnisotropicSet<S, 3> aniso_set(int n, unsigned seed) {
  std::mt19937 rng(seed);
  gkc::AnisotropicSet<S, 3> a;
  for (int i = 0; i < n; ++i) a.push_back(gkc::Anisotropic<S, 3>(random_point<S>(rng), random_covariance<S>(rng)));
  return a;
}

// Observations with individual variances (octree leaves of levels 3-6 of a 2 m cube, jittered
// so no two chunks share one variance): the general, slowest case of the fast path.
template <class S>
gkc::IsotropicSet<S, 3> iso_set(int n, unsigned seed, double scale = 1.0) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> level(3, 6);
  std::uniform_real_distribution<double> jitter(0.8, 1.25);
  gkc::IsotropicSet<S, 3> b;
  for (int j = 0; j < n; ++j) {
    const double half = 1.0 / (1 << level(rng));
    b.push_back(gkc::Isotropic<S, 3>(random_point<S>(rng), S(scale * half * half * jitter(rng))));
  }
  return b;
}

template <class A, class B>
void run_fast(benchmark::State& state, const A& a, const B& b) {
  gkc::CorrelationWorkspace<typename A::Scalar, 3> ws;
  gkc::MeansMatrix<typename A::Scalar, 3> J;
  for (auto _ : state) {
    auto v = gkc::correlation(a, b, ws, {}, &J);
    benchmark::DoNotOptimize(v);
    benchmark::DoNotOptimize(J.data());
  }
  state.SetItemsProcessed(state.iterations() * a.size() * b.size());
}

template <class A, class B>
void run_naive(benchmark::State& state, const A& a, const B& b) {
  gkc::MeansMatrix<typename A::Scalar, 3> J;
  for (auto _ : state) {
    auto v = gkc::testing::naive_correlation(a, b, &J);
    benchmark::DoNotOptimize(v);
    benchmark::DoNotOptimize(J.data());
  }
  state.SetItemsProcessed(state.iterations() * a.size() * b.size());
}

template <class S>
void BM_iso_iso(benchmark::State& s) { run_fast(s, iso_set<S>(kTemplate, 1, 16.0), iso_set<S>(int(s.range(0)), 2)); }
template <class S>
void BM_aniso_iso(benchmark::State& s) { run_fast(s, aniso_set<S>(kTemplate, 1), iso_set<S>(int(s.range(0)), 2)); }
template <class S>
void BM_aniso_aniso(benchmark::State& s) { run_fast(s, aniso_set<S>(kTemplate, 1), aniso_set<S>(int(s.range(0)), 2)); }
template <class S>
void BM_naive_iso_iso(benchmark::State& s) { run_naive(s, iso_set<S>(kTemplate, 1, 16.0), iso_set<S>(int(s.range(0)), 2)); }
template <class S>
void BM_naive_aniso_iso(benchmark::State& s) { run_naive(s, aniso_set<S>(kTemplate, 1), iso_set<S>(int(s.range(0)), 2)); }
template <class S>
void BM_naive_aniso_aniso(benchmark::State& s) { run_naive(s, aniso_set<S>(kTemplate, 1), aniso_set<S>(int(s.range(0)), 2)); }

// Octree-like observations: runs of 64 leaves share one variance, so the per-pair S⁻¹ is shared.
template <class S>
void BM_levels_aniso_iso(benchmark::State& state) {
  auto b = iso_set<S>(int(state.range(0)), 2);
  for (Eigen::Index j = 0; j < b.size(); ++j) b.variances[j] = S(std::pow(0.5, 2 * (3 + (j / 64) % 4)));
  run_fast(state, aniso_set<S>(kTemplate, 1), b);
}

}  // namespace

#define GKC_KC_BENCH(fn, name, S) \
  BENCHMARK_TEMPLATE(fn, S)->Name(name "/" #S)->Arg(256)->Arg(2048)->Arg(16384)->UseRealTime()

GKC_KC_BENCH(BM_iso_iso, "kc/iso_iso", float);
GKC_KC_BENCH(BM_iso_iso, "kc/iso_iso", double);
GKC_KC_BENCH(BM_aniso_iso, "kc/aniso_iso", float);
GKC_KC_BENCH(BM_aniso_iso, "kc/aniso_iso", double);
GKC_KC_BENCH(BM_aniso_aniso, "kc/aniso_aniso", float);
GKC_KC_BENCH(BM_aniso_aniso, "kc/aniso_aniso", double);
GKC_KC_BENCH(BM_naive_iso_iso, "kc_naive/iso_iso", float);
GKC_KC_BENCH(BM_naive_iso_iso, "kc_naive/iso_iso", double);
GKC_KC_BENCH(BM_naive_aniso_iso, "kc_naive/aniso_iso", float);
GKC_KC_BENCH(BM_naive_aniso_iso, "kc_naive/aniso_iso", double);
GKC_KC_BENCH(BM_naive_aniso_aniso, "kc_naive/aniso_aniso", float);
GKC_KC_BENCH(BM_naive_aniso_aniso, "kc_naive/aniso_aniso", double);
GKC_KC_BENCH(BM_levels_aniso_iso, "kc_levels/aniso_iso", float);
GKC_KC_BENCH(BM_levels_aniso_iso, "kc_levels/aniso_iso", double);
