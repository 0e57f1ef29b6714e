/// @file
/// Topology-aware local learning (§4.3, eqs. 4.9–4.10): repeated MAP gradient steps on random
/// precomputed neighbourhoods X_L, updating their latent points and the shared hyperparameters.
#pragma once

#include <gkc/gp/model.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace gkc {
namespace gp {

/// Neighbourhoods for local learning: column l holds the indices of the patch X_L around reference
/// point l (e.g. the default 120 points spanning layers from gkc::manifold's topology-aware
/// neighbourhoods; the same layout as gkc::NeighbourMatrix). The reference itself is added if absent.
using Neighbourhoods = Eigen::Matrix<Eigen::Index, Eigen::Dynamic, Eigen::Dynamic>;

/// Options of learn_local(). Step sizes follow η_t = η_0 / (1 + decay·t).
struct LocalLearningOptions {
  int iterations = 1000;           ///< local steps (default 1000)
  double latent_step = 1e-3;       ///< η_0 for latent coordinates (default 1e-3)
  double hyper_step = 1e-4;        ///< η_0 for log hyperparameters and log output scales (default 1e-4)
  double decay = 1e-3;             ///< schedule decay per step (default 1e-3; 0 = constant steps)
  double max_change = 0.1;         ///< clip on any single coordinate's change per step (default 0.1)
  std::uint64_t seed = 1;          ///< seed of the reference-point sequence (default 1): same seed, same result

  void validate() const {
    if (iterations < 0) throw std::invalid_argument("LocalLearningOptions::iterations must be >= 0");
    if (!(latent_step >= 0) || !(hyper_step >= 0) || !std::isfinite(latent_step) || !std::isfinite(hyper_step))
      throw std::invalid_argument("LocalLearningOptions::latent_step / hyper_step must be finite and >= 0");
    if (!(decay >= 0) || !std::isfinite(decay)) throw std::invalid_argument("LocalLearningOptions::decay must be finite and >= 0");
    if (!(max_change > 0)) throw std::invalid_argument("LocalLearningOptions::max_change must be > 0");
  }
};

/// Outcome of learn_local().
template <class S>
struct LocalLearningResult {
  int steps = 0;              ///< steps taken
  int skipped = 0;            ///< steps skipped because the patch objective was not finite
  std::vector<S> values;      ///< patch objective before each step (eq. 4.10)
};

/// Scratch of local_step(), reused across steps.
template <class S>
struct LocalWorkspace {
  ModelWorkspace<S> model;
  ModelGradient<S> gradient;
  std::vector<Eigen::Index> patch;
};

namespace internal {

template <class S>
S clipped(S step, S limit) {
  return std::max(-limit, std::min(limit, step));
}

template <class Model>
void check_local_model(const Model& m) {
  validate_model(m);
  if (m.back_constrained())
    throw std::invalid_argument("gp local learning: back-constrained models (BC-GPLVM) are not supported; use learn()");
}

}  // namespace internal

/// One local MAP step (eqs. 4.9–4.10) on the patch `patch` (sorted, distinct row indices):
/// x_i ← x_i − η_X ∂L_L/∂x_i for i in the patch, θ ← θ − η_θ ∂L_L/∂θ, each change clipped to
/// ±max_change. Returns the patch objective before the step (+∞: nothing changed).
template <class Model>
typename Model::ScalarType local_step(Model& m, const std::vector<Eigen::Index>& patch, typename Model::ScalarType latent_step,
                                      typename Model::ScalarType hyper_step, typename Model::ScalarType max_change,
                                      LocalWorkspace<typename Model::ScalarType>& ws) {
  using S = typename Model::ScalarType;
  const S value = model_objective(m, ws.model, &ws.gradient, &patch);
  if (!std::isfinite(double(value)) || !ws.gradient.x.allFinite()) return std::numeric_limits<S>::infinity();
  const Eigen::Index d = m.latent_dim();
  for (std::size_t a = 0; a < patch.size(); ++a)
    for (Eigen::Index c = 0; c < d; ++c)
      m.x(patch[a], c) -= internal::clipped(latent_step * ws.gradient.x(Eigen::Index(a), c), max_change);
  auto update = [&](auto& kernel, const Vector<S>& g) {
    internal::visit_parts(kernel, [&](auto& part, int offset) {
      for (int i = 0; i < part.num_parameters; ++i) part.theta[i] -= internal::clipped(hyper_step * g[offset + i], max_change);
    });
  };
  update(m.kernel_y, ws.gradient.theta_y);
  if (m.dynamics != Dynamics::none) update(m.kernel_x, ws.gradient.theta_x);
  for (Eigen::Index j = 0; j < m.log_scales.size(); ++j)
    m.log_scales[j] -= internal::clipped(hyper_step * ws.gradient.log_scales[j], max_change);
  return value;
}

/// Topology-aware local learning (§4.3): for t = 0 … iterations−1 picks a reference point l
/// uniformly at random (std::mt19937_64 seeded with options.seed, l = draw mod N), takes the patch
/// neighbourhoods.col(l) ∪ {l}, and applies local_step() with η_t = η_0/(1 + decay·t).
/// Deterministic for a given seed.
/// @throws std::invalid_argument for bad options, a back-constrained model, neighbourhoods not
///         having N columns, or an index outside [0, N).
template <class Model>
LocalLearningResult<typename Model::ScalarType> learn_local(Model& m, const Neighbourhoods& neighbourhoods,
                                                            const LocalLearningOptions& options = {}) {
  using S = typename Model::ScalarType;
  options.validate();
  internal::check_local_model(m);
  const Eigen::Index n = m.size();
  if (neighbourhoods.cols() != n || neighbourhoods.rows() < 1) {
    std::ostringstream os;
    os << "gp::learn_local: neighbourhoods are " << neighbourhoods.rows() << " × " << neighbourhoods.cols()
       << ", expected M × N with N = " << n << " (column l = patch of point l)";
    throw std::invalid_argument(os.str());
  }
  for (Eigen::Index l = 0; l < n; ++l)
    for (Eigen::Index a = 0; a < neighbourhoods.rows(); ++a)
      if (neighbourhoods(a, l) < 0 || neighbourhoods(a, l) >= n) {
        std::ostringstream os;
        os << "gp::learn_local: neighbourhoods(" << a << ", " << l << ") = " << neighbourhoods(a, l) << " is outside [0, " << n << ")";
        throw std::invalid_argument(os.str());
      }
  LocalLearningResult<S> out;
  out.values.reserve(std::size_t(options.iterations));
  LocalWorkspace<S> ws;
  ws.patch.reserve(std::size_t(neighbourhoods.rows() + 1));
  std::mt19937_64 rng(options.seed);
  for (int t = 0; t < options.iterations; ++t) {
    const Eigen::Index l = Eigen::Index(rng() % std::uint64_t(n));
    ws.patch.assign(neighbourhoods.col(l).data(), neighbourhoods.col(l).data() + neighbourhoods.rows());
    ws.patch.push_back(l);
    std::sort(ws.patch.begin(), ws.patch.end());
    ws.patch.erase(std::unique(ws.patch.begin(), ws.patch.end()), ws.patch.end());
    const double schedule = 1.0 / (1.0 + options.decay * double(t));
    const S value = local_step(m, ws.patch, S(options.latent_step * schedule), S(options.hyper_step * schedule),
                               S(options.max_change), ws);
    out.values.push_back(value);
    if (!std::isfinite(double(value))) ++out.skipped;
    ++out.steps;
  }
  return out;
}

}  // namespace gp
}  // namespace gkc
