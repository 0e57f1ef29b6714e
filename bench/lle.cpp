// LLE benchmarks: kNN + reconstruction weights in 59-D (lle/weights/<N>), the full three-step
// embedding (lle/embed/<N>), and the dense vs sparse eigensolver crossover (lle/eigen_*/<N>).
//
// Data: synthetic gait-like motion vectors, 59-D like the dissertation's joint-angle poses
// (§3.4.1), on a 2-D torus-like manifold: gait parameter θ on a loop, pose phase φ on a loop,
// y_c = m_c(θ) + a_c(θ) sin(φ + b_c) + 0.3 a_c(θ) sin(2φ + e_c) + 0.01 noise. Fixed seeds.
#include <benchmark/benchmark.h>
#include <gkc/manifold/lle.hpp>

#include <cmath>
#include <random>

namespace {

Eigen::MatrixXd gait_like_data(Eigen::Index n, unsigned seed) {
  const Eigen::Index dim = 59;
  const Eigen::Index poses = n <= 2000 ? 30 : 100;
  const Eigen::Index gaits = (n + poses - 1) / poses;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 6.283185307179586);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::VectorXd amp(dim), ph_m(dim), ph_a(dim), b(dim), e(dim);
  for (Eigen::Index c = 0; c < dim; ++c) {
    amp(c) = 0.5 + std::abs(g(rng));
    ph_m(c) = u(rng);
    ph_a(c) = u(rng);
    b(c) = u(rng);
    e(c) = u(rng);
  }
  Eigen::MatrixXd y(n, dim);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double theta = 6.283185307179586 * static_cast<double>(i / poses) / static_cast<double>(gaits);
    const double phi = 6.283185307179586 * static_cast<double>(i % poses) / static_cast<double>(poses);
    for (Eigen::Index c = 0; c < dim; ++c) {
      const double a = 1.0 + 0.5 * std::sin(theta + ph_a(c));
      y(i, c) = amp(c) * std::cos(theta + ph_m(c)) + a * std::sin(phi + b(c)) + 0.3 * a * std::sin(2 * phi + e(c)) +
                0.01 * g(rng);
    }
  }
  return y;
}

void lle_weights_bench(benchmark::State& state) {
  const Eigen::MatrixXd y = gait_like_data(state.range(0), 1);
  for (auto _ : state) {
    auto w = gkc::lle_weights(y, 10);
    benchmark::DoNotOptimize(w.weights.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

void lle_embed_bench(benchmark::State& state) {
  const Eigen::MatrixXd y = gait_like_data(state.range(0), 2);
  bool converged = true;
  for (auto _ : state) {
    auto e = gkc::lle(y, 10, 3);
    converged = converged && e.converged;
    benchmark::DoNotOptimize(e.coordinates.data());
  }
  if (!converged) state.SkipWithError("eigensolver did not converge");
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

template <gkc::EigenMethod Method>
void eigen_bench(benchmark::State& state) {
  const Eigen::MatrixXd y = gait_like_data(state.range(0), 3);
  const Eigen::SparseMatrix<double> m = gkc::lle_cost_matrix(gkc::lle_weights(y, 10));
  gkc::SmallestEigenOptions opt;
  opt.method = Method;
  for (auto _ : state) {
    auto r = gkc::smallest_eigenpairs(m, 4, opt);
    benchmark::DoNotOptimize(r.vectors.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

}  // namespace

BENCHMARK(lle_weights_bench)->Name("lle/weights")->Arg(1800)->Arg(20000)->Unit(benchmark::kMillisecond);
BENCHMARK(lle_embed_bench)->Name("lle/embed")->Arg(1800)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(eigen_bench, gkc::EigenMethod::dense)->Name("lle/eigen_dense")->Arg(100)->Arg(200)->Arg(400)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(eigen_bench, gkc::EigenMethod::sparse)->Name("lle/eigen_sparse")->Arg(100)->Arg(200)->Arg(400)->Unit(benchmark::kMillisecond);
