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
#include <thread>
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
  /// Patches evaluated concurrently (default 1). With T > 1 each round draws T reference points,
  /// drops any whose patch overlaps an earlier one of the round, evaluates the remaining patch
  /// gradients on T threads against the same model, then applies the updates in draw order.
  /// Deterministic for a given seed and T (results differ between T values).
  int threads = 1;

  void validate() const {
    if (threads < 1) throw std::invalid_argument("LocalLearningOptions::threads must be >= 1");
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

namespace internal {

/// x_i ← x_i − η_X g_x, θ ← θ − η_θ g_θ on the patch, each change clipped to ±max_change.
template <class Model, class S>
void apply_local_update(Model& m, const std::vector<Eigen::Index>& patch, const ModelGradient<S>& g, S latent_step,
                        S hyper_step, S max_change) {
  for (std::size_t a = 0; a < patch.size(); ++a)
    for (Eigen::Index c = 0; c < m.latent_dim(); ++c)
      m.x(patch[a], c) -= clipped(latent_step * g.x(Eigen::Index(a), c), max_change);
  auto update = [&](auto& kernel, const Vector<S>& gt) {
    visit_parts(kernel, [&](auto& part, int offset) {
      for (int i = 0; i < part.num_parameters; ++i) part.theta[i] -= clipped(hyper_step * gt[offset + i], max_change);
    });
  };
  update(m.kernel_y, g.theta_y);
  if (m.dynamics != Dynamics::none) update(m.kernel_x, g.theta_x);
  for (Eigen::Index j = 0; j < m.log_scales.size(); ++j) m.log_scales[j] -= clipped(hyper_step * g.log_scales[j], max_change);
}

/// Patch objective and gradient into ws; +∞ if not finite.
template <class Model, class S>
S evaluate_patch(const Model& m, const std::vector<Eigen::Index>& patch, LocalWorkspace<S>& ws) {
  const S value = model_objective(m, ws.model, &ws.gradient, &patch);
  if (!std::isfinite(double(value)) || !ws.gradient.x.allFinite()) return std::numeric_limits<S>::infinity();
  return value;
}

/// Sorted, distinct patch of reference l: neighbourhoods.col(l) ∪ {l}.
inline void make_patch(const Neighbourhoods& hoods, Eigen::Index l, std::vector<Eigen::Index>& patch) {
  patch.assign(hoods.col(l).data(), hoods.col(l).data() + hoods.rows());
  patch.push_back(l);
  std::sort(patch.begin(), patch.end());
  patch.erase(std::unique(patch.begin(), patch.end()), patch.end());
}

}  // namespace internal

/// One local MAP step (eqs. 4.9–4.10) on the patch `patch` (sorted, distinct row indices):
/// x_i ← x_i − η_X ∂L_L/∂x_i for i in the patch, θ ← θ − η_θ ∂L_L/∂θ, each change clipped to
/// ±max_change. Returns the patch objective before the step (+∞: nothing changed).
template <class Model>
typename Model::ScalarType local_step(Model& m, const std::vector<Eigen::Index>& patch, typename Model::ScalarType latent_step,
                                      typename Model::ScalarType hyper_step, typename Model::ScalarType max_change,
                                      LocalWorkspace<typename Model::ScalarType>& ws) {
  const auto value = internal::evaluate_patch(m, patch, ws);
  if (std::isfinite(double(value))) internal::apply_local_update(m, patch, ws.gradient, latent_step, hyper_step, max_change);
  return value;
}

/// Topology-aware local learning (§4.3): for t = 0 … iterations−1 picks a reference point l
/// uniformly at random (std::mt19937_64 seeded with options.seed, l = draw mod N), takes the patch
/// neighbourhoods.col(l) ∪ {l}, and applies local_step() with η_t = η_0/(1 + decay·t); with
/// options.threads > 1, non-overlapping patches of a round are evaluated concurrently. Every
/// applied or skipped (non-finite) patch counts as a step; draws dropped for overlap do not. Deterministic for a given seed and thread count.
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
  const std::size_t t_count = std::size_t(options.threads);
  std::vector<LocalWorkspace<S>> ws(t_count);
  std::vector<S> values(t_count);
  std::vector<char> used(std::size_t(n), 0);
  std::vector<std::size_t> active;
  std::mt19937_64 rng(options.seed);
  int t = 0;
  while (t < options.iterations) {
    // draw this round's references; keep those whose patches do not overlap
    active.clear();
    const int round = std::min<int>(options.threads, options.iterations - t);
    for (int k = 0; k < round; ++k) {
      const Eigen::Index l = Eigen::Index(rng() % std::uint64_t(n));
      std::vector<Eigen::Index>& patch = ws[active.size()].patch;
      internal::make_patch(neighbourhoods, l, patch);
      const bool overlaps = std::any_of(patch.begin(), patch.end(), [&](Eigen::Index i) { return used[std::size_t(i)] != 0; });
      if (overlaps) continue;
      for (Eigen::Index i : patch) used[std::size_t(i)] = 1;
      active.push_back(active.size());
    }
    if (active.size() == 1) {
      values[0] = internal::evaluate_patch(m, ws[0].patch, ws[0]);
    } else {
      std::vector<std::thread> pool;
      for (std::size_t k = 1; k < active.size(); ++k)
        pool.emplace_back([&, k] { values[k] = internal::evaluate_patch(m, ws[k].patch, ws[k]); });
      values[0] = internal::evaluate_patch(m, ws[0].patch, ws[0]);
      for (auto& th : pool) th.join();
    }
    for (std::size_t k = 0; k < active.size(); ++k) {
      const double schedule = 1.0 / (1.0 + options.decay * double(t));
      if (std::isfinite(double(values[k])))
        internal::apply_local_update(m, ws[k].patch, ws[k].gradient, S(options.latent_step * schedule),
                                     S(options.hyper_step * schedule), S(options.max_change));
      else
        ++out.skipped;
      for (Eigen::Index i : ws[k].patch) used[std::size_t(i)] = 0;
      out.values.push_back(values[k]);
      ++out.steps;
      ++t;
    }
  }
  return out;
}

}  // namespace gp
}  // namespace gkc
