// Value + pose gradient of the segment-scaled AGKC (eqs. 6.5, 7.8-7.20) for the body and hand
// presets, and in the same binary the bare many-pairs kernel correlation on the same pairs
// (posed template already in place, value + ∂/∂μ + ∂/∂Σ), so that the articulated overhead
// (posing, forward kinematics, backward pass) is measured as a ratio.
//   agkc/<model>/<scalar>/<N>         exact gradient (default options)
//   agkc_frozen/<model>/<scalar>/<N>  frozen-covariance gradient (§7.4)
//   kc/<model>/<scalar>/<N>           bare kernel correlation, value + mean and covariance gradients
// items = kernel pairs (M template × N observation kernels).
#include <benchmark/benchmark.h>

#include <gkc/articulated.hpp>
#include <random>
#include <string>

namespace {

/// N observation kernels drawn from the template posed at a nearby pose: points from each posed
/// Gaussian, variances from two octree levels (`sigma` and 1.5·sigma).
template <class Scalar>
gkc::IsotropicSet<Scalar, 3> observation(const gkc::ArticulatedModel<Scalar>& model, int n, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  gkc::PoseVector<Scalar> theta = gkc::rest_pose(model.skeleton());
  for (Eigen::Index k = 0; k < theta.size(); ++k) theta[k] += Scalar(0.05 * g(rng));
  const auto posed = gkc::pose_model(model, theta);
  gkc::MeansMatrix<Scalar, 3> means(3, n);
  Eigen::Array<Scalar, 1, Eigen::Dynamic> var(n);
  for (int j = 0; j < n; ++j) {
    const Eigen::Index i = j % posed.anisotropic.size();
    const Eigen::Matrix<Scalar, 3, 1> z(Scalar(g(rng)), Scalar(g(rng)), Scalar(g(rng)));
    means.col(j) = posed.anisotropic.means.col(i) +
                   posed.anisotropic.frame(i) * posed.anisotropic.eigenvalues(i).cwiseSqrt().cwiseProduct(z);
    const double s = (j / 64) % 3 == 0 ? sigma : 1.5 * sigma;
    var[j] = Scalar(s * s);
  }
  return gkc::IsotropicSet<Scalar, 3>(means, var);
}

template <class Scalar>
gkc::ArticulatedModel<Scalar> preset(const std::string& name) {
  return name == "body" ? gkc::body_model<Scalar>() : gkc::hand_model<Scalar>();
}

template <class Scalar>
gkc::PoseVector<Scalar> evaluation_pose(const gkc::Skeleton<Scalar>& s) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  gkc::PoseVector<Scalar> theta = gkc::rest_pose(s);
  for (Eigen::Index k = 0; k < theta.size(); ++k) theta[k] += Scalar(0.1 * g(rng));
  return theta;
}

template <class Scalar>
void bm_agkc(benchmark::State& state, std::string model_name, int n, bool exact) {
  const auto model = preset<Scalar>(model_name);
  const auto obs = observation(model, n, model_name == "body" ? 0.02 : 0.006, 11);
  const gkc::PoseVector<Scalar> theta = evaluation_pose(model.skeleton());
  gkc::ArticulatedWorkspace<Scalar> ws;
  gkc::ArticulatedOptions<Scalar> options;
  options.exact_covariance_gradient = exact;
  gkc::PoseVector<Scalar> J;
  for (auto _ : state) {
    benchmark::DoNotOptimize(gkc::articulated_correlation(model, theta, obs, ws, options, &J));
    benchmark::DoNotOptimize(J.data());
  }
  state.SetItemsProcessed(state.iterations() * model.size() * n);
}

template <class Scalar>
void bm_kc(benchmark::State& state, std::string model_name, int n) {
  const auto model = preset<Scalar>(model_name);
  const auto obs = observation(model, n, model_name == "body" ? 0.02 : 0.006, 11);
  auto posed = gkc::pose_model(model, evaluation_pose(model.skeleton()));
  for (Eigen::Index i = 0; i < model.size(); ++i) posed.anisotropic.weights[i] = model.segment_scale(i);
  gkc::CorrelationWorkspace<Scalar, 3> ws;
  gkc::MeansMatrix<Scalar, 3> J_means;
  std::vector<Eigen::Matrix<Scalar, 3, 3>> J_cov;
  for (auto _ : state) {
    benchmark::DoNotOptimize(gkc::correlation(posed.anisotropic, obs, ws, {}, &J_means, &J_cov));
    benchmark::DoNotOptimize(J_means.data());
  }
  state.SetItemsProcessed(state.iterations() * model.size() * n);
}

template <class Scalar>
void register_all(const char* scalar) {
  struct Case {
    const char* model;
    int n;
  };
  for (const Case c : {Case{"body", 500}, Case{"body", 1500}, Case{"body", 5000}, Case{"hand", 1500}}) {
    const std::string tail = std::string(c.model) + "/" + scalar + "/" + std::to_string(c.n);
    benchmark::RegisterBenchmark(("agkc/" + tail).c_str(), bm_agkc<Scalar>, std::string(c.model), c.n, true)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("agkc_frozen/" + tail).c_str(), bm_agkc<Scalar>, std::string(c.model), c.n, false)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("kc/" + tail).c_str(), bm_kc<Scalar>, std::string(c.model), c.n)
        ->Unit(benchmark::kMicrosecond);
  }
}

const bool registered = [] {
  register_all<float>("float");
  register_all<double>("double");
  return true;
}();

}  // namespace
