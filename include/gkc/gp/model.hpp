/// @file
/// GPLVM, scaled GPLVM, BC-GPLVM, GPDM, B-GPDM and LL-GPDM as one model type: the negative log
/// posterior of eq. 3.4 (eq. 3.2 alone for GPLVM) with its gradient, full or on a patch (eq. 4.10).
///
/// Negative log posterior (everything gkc minimises):
/// \f$\mathcal{L} = -\ln p(Y|X,\beta) - \lambda \ln p(X|\alpha) - \ln p(\alpha) - \ln p(\beta) - \ln p(X|W)\f$
/// with λ = 1 (GPDM) or D/d (balanced GPDM [56]); the dynamics term is absent for GPLVM and the
/// topology term absent unless a TopologyPrior is set (LL-GPDM). Parameter vector of the learners:
/// [vec(X) column-major, or vec(A) for BC-GPLVM] [θ_Y] [θ_X if dynamics] [ln w if output scales].
#pragma once

#include <gkc/gp/kernels.hpp>
#include <gkc/gp/likelihood.hpp>
#include <gkc/gp/topology_prior.hpp>

#include <Eigen/Core>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace gkc {
namespace gp {

/// Latent dynamics prior p(X|α) (eq. 3.3).
enum class Dynamics {
  none,      ///< GPLVM / BC-GPLVM (eq. 3.2 only)
  gpdm,      ///< GPDM: λ = 1
  balanced,  ///< B-GPDM [56]: the dynamics term re-weighted by λ = D/d
};

/// How the dynamics term treats several sequences.
enum class SequenceCoupling {
  /// One GP over the within-sequence transitions of all sequences (Wang et al.'s multi-sequence
  /// GPDM; the default): X_in stacks every x_{s,1:n_s−1}, X_out every x_{s,2:n_s}.
  joint,
  /// One independent GP term per sequence sharing α (block-diagonal K_X).
  separate,
};

/// Options of make_model(). Defaults give a 3-D GPLVM.
struct ModelOptions {
  Eigen::Index latent_dim = 3;                 ///< d (default 3)
  Dynamics dynamics = Dynamics::none;          ///< default none (GPLVM)
  SequenceCoupling coupling = SequenceCoupling::joint;
  std::vector<Eigen::Index> sequence_lengths;  ///< rows of Y per sequence, in order; empty = one sequence
  bool output_scales = false;                  ///< learn a scale w_j per data dimension (scaled GPLVM [55]); default off
  bool hyperpriors = true;                     ///< p(α) p(β) ∝ ∏ 1/α (kernels' prior_signs); default on
  bool first_point_prior = true;               ///< −ln p(x_{s,1}) = ½‖x_{s,1}‖² per sequence with dynamics; default on
  /// γ of the RBF back-constraint mapping X = K_bc(Y, Y) A (BC-GPLVM [53]); 0 = no back constraint (default).
  double back_constraint_inverse_width = 0;

  void validate() const {
    if (latent_dim < 1) throw std::invalid_argument("ModelOptions::latent_dim must be >= 1");
    if (!(back_constraint_inverse_width >= 0) || !std::isfinite(back_constraint_inverse_width))
      throw std::invalid_argument("ModelOptions::back_constraint_inverse_width must be finite and >= 0");
    for (std::size_t s = 0; s < sequence_lengths.size(); ++s)
      if (sequence_lengths[s] < 1) {
        std::ostringstream os;
        os << "ModelOptions::sequence_lengths[" << s << "] = " << sequence_lengths[s] << " must be >= 1";
        throw std::invalid_argument(os.str());
      }
  }
};

/// A GP latent variable model. Invariants (checked by validate_model()): y is N × D, x is N × d
/// with d = Dim when the kernels' latent dimension Dim is fixed, log_scales is empty or D,
/// sequence_lengths sum to N, topology is empty or N points in d dimensions, back_weights is
/// empty or N × d with back_kernel N × N and x = back_kernel·back_weights.
///
/// Both kernels take latent points, so they share the compile-time latent dimension Dim
/// (Eigen::Dynamic by default; e.g. FixedGpModel<double, 3> evaluates its kernels on fixed-size
/// 3-vectors). X itself is stored N × d with a run-time d either way.
template <class Scalar, class KernelY = RbfBiasWhite<Scalar>, class KernelX = RbfLinearWhite<Scalar, KernelY::Dim>>
struct GpModel {
  using ScalarType = Scalar;
  using KernelYType = KernelY;
  using KernelXType = KernelX;
  static constexpr int Dim = KernelY::Dim;  ///< latent dimension at compile time (Eigen::Dynamic: any)
  static_assert(int(KernelX::Dim) == int(KernelY::Dim), "GpModel: KernelY and KernelX must have the same latent dimension Dim");
  static_assert(std::is_same_v<typename KernelY::Scalar, Scalar> && std::is_same_v<typename KernelX::Scalar, Scalar>,
                "GpModel: kernels must use the model's Scalar");

  Matrix<Scalar> y;            ///< N × D training data with the mean removed
  RowVector<Scalar> y_mean;    ///< 1 × D mean added back by prediction
  Matrix<Scalar> x;            ///< N × d latent points, row i = x_i
  KernelY kernel_y;            ///< covariance of the mapping X → Y (β)
  KernelX kernel_x;            ///< covariance of the dynamics x_{t−1} → x_t (α)
  Vector<Scalar> log_scales;   ///< empty or D: ln w_j of the scaled GPLVM
  std::vector<Eigen::Index> sequence_lengths;  ///< rows per sequence (sum N)
  Dynamics dynamics = Dynamics::none;
  SequenceCoupling coupling = SequenceCoupling::joint;
  bool hyperpriors = true;
  bool first_point_prior = true;
  TopologyPrior<Scalar> topology;  ///< LL-GPDM's p(X|W); empty = none
  Matrix<Scalar> back_weights;     ///< BC-GPLVM weights A (N × d); empty = no back constraint
  Scalar back_inverse_width = 0;   ///< γ of the back-constraint RBF
  Matrix<Scalar> back_kernel;      ///< K_bc(Y, Y), N × N (not serialised; rebuilt on load)
  CholeskyOptions cholesky;

  Eigen::Index size() const { return y.rows(); }           ///< N
  Eigen::Index data_dim() const { return y.cols(); }       ///< D
  Eigen::Index latent_dim() const { return x.cols(); }     ///< d
  bool back_constrained() const { return back_weights.size() > 0; }
  /// λ of the dynamics term: 1 for GPDM, D/d for B-GPDM, 0 without dynamics.
  Scalar dynamics_weight() const {
    return dynamics == Dynamics::none ? Scalar(0)
           : dynamics == Dynamics::balanced ? Scalar(data_dim()) / Scalar(latent_dim())
                                            : Scalar(1);
  }
};

/// The default GPLVM / GPDM model (rbf + bias + white mapping, rbf + linear + white dynamics)
/// with a fixed latent dimension Dim (e.g. 2 or 3) for fixed-size kernel evaluation.
template <class Scalar, int Dim = Eigen::Dynamic>
using FixedGpModel = GpModel<Scalar, RbfBiasWhite<Scalar, Dim>, RbfLinearWhite<Scalar, Dim>>;

/// Throws std::invalid_argument naming the first violated invariant of GpModel.
template <class Model>
void validate_model(const Model& m) {
  const Eigen::Index n = m.y.rows(), dim = m.y.cols(), d = m.x.cols();
  auto fail = [](const std::string& s) { throw std::invalid_argument("gp model: " + s); };
  if (n < 2 || dim < 1) fail("y must be N × D with N >= 2, D >= 1");
  if (m.x.rows() != n || d < 1) fail("x must be N × d (N = rows of y), d >= 1");
  if (Model::Dim != Eigen::Dynamic && d != Model::Dim)
    fail("x has " + std::to_string(d) + " columns but the model type is compiled for latent dimension Dim = " +
         std::to_string(int(Model::Dim)));
  if (m.y_mean.size() != dim) fail("y_mean must have D entries");
  if (m.log_scales.size() != 0 && m.log_scales.size() != dim) fail("log_scales must be empty or have D entries");
  if (!m.y.allFinite()) fail("y has a non-finite entry");
  if (!m.x.allFinite()) fail("x has a non-finite entry");
  Eigen::Index total = 0;
  for (std::size_t s = 0; s < m.sequence_lengths.size(); ++s) {
    if (m.sequence_lengths[s] < 1) fail("sequence_lengths[" + std::to_string(s) + "] < 1");
    total += m.sequence_lengths[s];
  }
  if (!m.sequence_lengths.empty() && total != n)
    fail("sequence_lengths sum to " + std::to_string(total) + ", not N = " + std::to_string(n));
  if (!m.topology.empty() && (m.topology.size() != n || m.topology.dimension() != d))
    fail("topology prior is for " + std::to_string(m.topology.size()) + " points in " +
         std::to_string(m.topology.dimension()) + " dimensions, model has N = " + std::to_string(n) + ", d = " + std::to_string(d));
  if (m.back_constrained() && (m.back_weights.rows() != n || m.back_weights.cols() != d || m.back_kernel.rows() != n ||
                               m.back_kernel.cols() != n))
    fail("back_weights must be N × d and back_kernel N × N");
}

/// Scratch storage for model_objective(); one per model, reused across evaluations.
template <class Scalar>
struct ModelWorkspace {
  LikelihoodWorkspace<Scalar> likelihood;
  Matrix<Scalar> xl, yl, xin, xout, dxin, dxout;
  /// N × d gradient of the topology term of the last evaluation with a gradient, over all rows:
  /// on a patch it is also non-zero at the centres' neighbours outside the patch (BC-GPLVM local
  /// learning chains those through the back constraint).
  Matrix<Scalar> dtopo;
  std::vector<Eigen::Index> position, source, target, sequence_of;
  std::vector<char> is_start;
  CholeskyReport report_y;  ///< factorisation of K_Y in the last evaluation
  CholeskyReport report_x;  ///< worst factorisation of K_X in the last evaluation
};

/// Gradient of model_objective() with respect to the model's blocks.
template <class Scalar>
struct ModelGradient {
  Matrix<Scalar> x;           ///< N × d (M × d on a patch, rows in patch order)
  Vector<Scalar> theta_y;     ///< KernelY::num_parameters
  Vector<Scalar> theta_x;     ///< KernelX::num_parameters
  Vector<Scalar> log_scales;  ///< D (or empty)
};

namespace internal {

/// Sequence id of every row and whether it starts a sequence.
template <class Model, class S>
void sequence_tables(const Model& m, ModelWorkspace<S>& ws) {
  const Eigen::Index n = m.size();
  ws.sequence_of.assign(std::size_t(n), 0);
  ws.is_start.assign(std::size_t(n), 0);
  ws.is_start[0] = 1;
  if (m.sequence_lengths.empty()) return;
  Eigen::Index row = 0;
  for (std::size_t s = 0; s < m.sequence_lengths.size(); ++s) {
    ws.is_start[std::size_t(row)] = 1;
    for (Eigen::Index k = 0; k < m.sequence_lengths[s]; ++k) ws.sequence_of[std::size_t(row++)] = Eigen::Index(s);
  }
}

}  // namespace internal

/// The negative log posterior \f$\mathcal{L}\f$ (eq. 3.4; eq. 4.10 on a patch) and, when grad is
/// non-null, its gradient. On a patch (subset = sorted, distinct row indices X_L) only the terms of
/// the patch enter: the mapping GP over X_L, the dynamics GP over the transitions x_i → x_{i+1}
/// with both ends in X_L, the topology energy of the patch's centres, and the full hyperpriors;
/// grad->x is then M × d in patch order. With subset = all rows this is exactly the full objective.
/// Returns +∞ (a numerical outcome, see ws.report_y / report_x) when a kernel matrix cannot be
/// factorised even with jitter.
template <class Model>
typename Model::ScalarType model_objective(const Model& m, ModelWorkspace<typename Model::ScalarType>& ws,
                                           ModelGradient<typename Model::ScalarType>* grad,
                                           const std::vector<Eigen::Index>* subset = nullptr) {
  using S = typename Model::ScalarType;
  const Eigen::Index n = m.size(), d = m.latent_dim(), dim = m.data_dim();
  const Eigen::Index count = subset ? Eigen::Index(subset->size()) : n;
  auto row = [&](Eigen::Index a) { return subset ? (*subset)[std::size_t(a)] : a; };
  if (grad) {
    grad->x.setZero(count, d);
    grad->theta_y.setZero(Model::KernelYType::num_parameters);
    grad->theta_x.setZero(Model::KernelXType::num_parameters);
    grad->log_scales.setZero(m.log_scales.size());
  }
  ws.report_x = CholeskyReport{};

  // Mapping term −ln p(Y_L | X_L, β) (eqs. 3.2, 4.7).
  S value;
  LikelihoodGradients<S> gy;
  if (grad) {
    gy.x = &grad->x;
    gy.theta = grad->theta_y.data();
    gy.log_scales = &grad->log_scales;
  }
  if (subset) {
    ws.xl.resize(count, d);
    ws.yl.resize(count, dim);
    for (Eigen::Index a = 0; a < count; ++a) {
      ws.xl.row(a) = m.x.row(row(a));
      ws.yl.row(a) = m.y.row(row(a));
    }
    value = likelihood_term(m.kernel_y, ws.xl, ws.yl, m.log_scales, S(1), ws.likelihood, gy, &ws.report_y, m.cholesky);
  } else {
    value = likelihood_term(m.kernel_y, m.x, m.y, m.log_scales, S(1), ws.likelihood, gy, &ws.report_y, m.cholesky);
  }
  if (!std::isfinite(double(value))) return value;
  const Matrix<S>& xl = subset ? ws.xl : m.x;

  // Dynamics term −λ ln p(X|α) (eq. 3.3) over the transitions inside the patch.
  if (m.dynamics != Dynamics::none) {
    internal::sequence_tables(m, ws);
    ws.position.assign(std::size_t(n), -1);
    for (Eigen::Index a = 0; a < count; ++a) ws.position[std::size_t(row(a))] = a;
    ws.source.clear();
    ws.target.clear();
    for (Eigen::Index a = 0; a < count; ++a) {
      const Eigen::Index i = row(a);
      if (i + 1 < n && !ws.is_start[std::size_t(i + 1)] && ws.position[std::size_t(i + 1)] >= 0) {
        ws.source.push_back(a);
        ws.target.push_back(ws.position[std::size_t(i + 1)]);
      }
    }
    const S lambda = m.dynamics_weight();
    const Vector<S> no_scales;
    std::size_t begin = 0;
    while (begin < ws.source.size()) {
      std::size_t end = ws.source.size();
      if (m.coupling == SequenceCoupling::separate) {
        const Eigen::Index seq = ws.sequence_of[std::size_t(row(ws.source[begin]))];
        end = begin;
        while (end < ws.source.size() && ws.sequence_of[std::size_t(row(ws.source[end]))] == seq) ++end;
      }
      const Eigen::Index t = Eigen::Index(end - begin);
      ws.xin.resize(t, d);
      ws.xout.resize(t, d);
      for (Eigen::Index k = 0; k < t; ++k) {
        ws.xin.row(k) = xl.row(ws.source[begin + std::size_t(k)]);
        ws.xout.row(k) = xl.row(ws.target[begin + std::size_t(k)]);
      }
      LikelihoodGradients<S> gx;
      if (grad) {
        ws.dxin.setZero(t, d);
        ws.dxout.setZero(t, d);
        gx.x = &ws.dxin;
        gx.y = &ws.dxout;
        gx.theta = grad->theta_x.data();
      }
      CholeskyReport rep;
      value += likelihood_term(m.kernel_x, ws.xin, ws.xout, no_scales, lambda, ws.likelihood, gx, &rep, m.cholesky);
      if (!rep.ok || rep.jitter > ws.report_x.jitter) ws.report_x = rep;
      if (!std::isfinite(double(value))) return value;
      if (grad)
        for (Eigen::Index k = 0; k < t; ++k) {
          grad->x.row(ws.source[begin + std::size_t(k)]) += ws.dxin.row(k);
          grad->x.row(ws.target[begin + std::size_t(k)]) += ws.dxout.row(k);
        }
      begin = end;
    }
    if (m.first_point_prior)
      for (Eigen::Index a = 0; a < count; ++a)
        if (ws.is_start[std::size_t(row(a))]) {
          value += S(0.5) * xl.row(a).squaredNorm();
          if (grad) grad->x.row(a) += xl.row(a);
        }
    if (m.hyperpriors) value += hyperprior(m.kernel_x, grad ? grad->theta_x.data() : nullptr);
  }
  if (m.hyperpriors) value += hyperprior(m.kernel_y, grad ? grad->theta_y.data() : nullptr);

  // Topology term −ln p(X_L | W_L) (eqs. 3.8, 4.6) over the patch's centres.
  if (!m.topology.empty()) {
    if (grad) ws.dtopo.setZero(n, d);
    value += topology_energy(m.topology, m.x, subset, grad ? &ws.dtopo : nullptr);
    if (grad)
      for (Eigen::Index a = 0; a < count; ++a) grad->x.row(a) += ws.dtopo.row(row(a));
  }
  return value;
}

/// Number of entries of the learners' parameter vector (layout in the file comment).
template <class Model>
Eigen::Index parameter_count(const Model& m) {
  return m.size() * m.latent_dim() + Model::KernelYType::num_parameters +
         (m.dynamics != Dynamics::none ? Model::KernelXType::num_parameters : 0) + m.log_scales.size();
}

/// The learners' parameter vector of m.
template <class Model>
Vector<typename Model::ScalarType> pack_parameters(const Model& m) {
  using S = typename Model::ScalarType;
  Vector<S> v(parameter_count(m));
  const Matrix<S>& latent = m.back_constrained() ? m.back_weights : m.x;
  Eigen::Index o = latent.size();
  v.head(o) = Eigen::Map<const Vector<S>>(latent.data(), o);
  v.segment(o, Model::KernelYType::num_parameters) = parameters(m.kernel_y).template cast<S>();
  o += Model::KernelYType::num_parameters;
  if (m.dynamics != Dynamics::none) {
    v.segment(o, Model::KernelXType::num_parameters) = parameters(m.kernel_x).template cast<S>();
    o += Model::KernelXType::num_parameters;
  }
  v.tail(m.log_scales.size()) = m.log_scales;
  return v;
}

/// Writes a parameter vector back into m (for BC-GPLVM also recomputes x = K_bc A).
template <class Model>
void unpack_parameters(Model& m, const Vector<typename Model::ScalarType>& v) {
  using S = typename Model::ScalarType;
  if (v.size() != parameter_count(m))
    throw std::invalid_argument("gp::unpack_parameters: vector has " + std::to_string(v.size()) + " entries, model needs " +
                                std::to_string(parameter_count(m)));
  const Eigen::Index n = m.size(), d = m.latent_dim();
  Eigen::Index o = n * d;
  if (m.back_constrained()) {
    m.back_weights = Eigen::Map<const Matrix<S>>(v.data(), n, d);
    m.x.noalias() = m.back_kernel * m.back_weights;
  } else {
    m.x = Eigen::Map<const Matrix<S>>(v.data(), n, d);
  }
  set_parameters(m.kernel_y, v.segment(o, Model::KernelYType::num_parameters));
  o += Model::KernelYType::num_parameters;
  if (m.dynamics != Dynamics::none) {
    set_parameters(m.kernel_x, v.segment(o, Model::KernelXType::num_parameters));
    o += Model::KernelXType::num_parameters;
  }
  m.log_scales = v.tail(m.log_scales.size());
}

/// The model gradient as a vector in pack_parameters() layout (BC-GPLVM: ∂L/∂A = K_bcᵀ ∂L/∂X).
template <class Model>
void pack_gradient(const Model& m, const ModelGradient<typename Model::ScalarType>& g, Vector<typename Model::ScalarType>& out) {
  using S = typename Model::ScalarType;
  out.resize(parameter_count(m));
  const Eigen::Index nd = m.size() * m.latent_dim();
  if (m.back_constrained()) {
    Eigen::Map<Matrix<S>>(out.data(), m.size(), m.latent_dim()).noalias() = m.back_kernel.transpose() * g.x;
  } else {
    out.head(nd) = Eigen::Map<const Vector<S>>(g.x.data(), nd);
  }
  Eigen::Index o = nd;
  out.segment(o, g.theta_y.size()) = g.theta_y;
  o += g.theta_y.size();
  if (m.dynamics != Dynamics::none) {
    out.segment(o, g.theta_x.size()) = g.theta_x;
    o += g.theta_x.size();
  }
  out.tail(m.log_scales.size()) = g.log_scales;
}

/// The objective in the form gkc's optimisers take, f(v, grad) over the packed parameters. It
/// keeps a working copy of the model; read the optimum back with unpack_parameters().
template <class Model>
struct ModelObjective {
  using S = typename Model::ScalarType;
  Model model;
  ModelWorkspace<S> workspace;
  ModelGradient<S> gradient;

  explicit ModelObjective(Model m) : model(std::move(m)) { validate_model(model); }
  S operator()(const Vector<S>& v, Vector<S>& g) {
    unpack_parameters(model, v);
    const S value = model_objective(model, workspace, &gradient);
    pack_gradient(model, gradient, g);
    return value;
  }
};

/// The model in another scalar type (e.g. a double-trained model for float prediction).
template <class To, class Model>
GpModel<To, rebind_scalar_t<typename Model::KernelYType, To>, rebind_scalar_t<typename Model::KernelXType, To>> cast_model(
    const Model& m) {
  GpModel<To, rebind_scalar_t<typename Model::KernelYType, To>, rebind_scalar_t<typename Model::KernelXType, To>> out;
  out.y = m.y.template cast<To>();
  out.y_mean = m.y_mean.template cast<To>();
  out.x = m.x.template cast<To>();
  set_parameters(out.kernel_y, parameters(m.kernel_y));
  set_parameters(out.kernel_x, parameters(m.kernel_x));
  out.log_scales = m.log_scales.template cast<To>();
  out.sequence_lengths = m.sequence_lengths;
  out.dynamics = m.dynamics;
  out.coupling = m.coupling;
  out.hyperpriors = m.hyperpriors;
  out.first_point_prior = m.first_point_prior;
  out.topology.sigma_sq = To(m.topology.sigma_sq);
  for (const auto& r : m.topology.residual) out.topology.residual.push_back(r.template cast<To>());
  out.back_weights = m.back_weights.template cast<To>();
  out.back_inverse_width = To(m.back_inverse_width);
  out.back_kernel = m.back_kernel.template cast<To>();
  out.cholesky = m.cholesky;
  return out;
}

namespace internal {

/// First d principal-component scores of centred Y, scaled so the first has unit variance.
template <class S>
Matrix<S> pca_scores(const Matrix<S>& centred, Eigen::Index d) {
  const Eigen::Index n = centred.rows();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred.template cast<double>(), Eigen::ComputeThinU);
  Eigen::MatrixXd scores = Eigen::MatrixXd::Zero(n, d);
  const Eigen::Index k = std::min<Eigen::Index>(d, svd.matrixU().cols());
  scores.leftCols(k) = svd.matrixU().leftCols(k) * svd.singularValues().head(k).asDiagonal();
  const double sd = std::sqrt(scores.col(0).squaredNorm() / double(n));
  if (sd > 0) scores /= sd;
  // deterministic tiny spread for dimensions beyond the data's rank
  for (Eigen::Index c = k; c < d; ++c)
    for (Eigen::Index i = 0; i < n; ++i) scores(i, c) = 1e-2 * std::sin(double(i * (c + 1)) + 0.5);
  return scores.cast<S>();
}

}  // namespace internal

/// Builds a model for data Y (N × D, row i = frame i): removes the mean, initialises X by PCA
/// (first component at unit variance), the mapping kernel at the data's variance and, for
/// BC-GPLVM, A by least squares so that K_bc A ≈ the PCA initialisation. The kernels' other
/// hyperparameters start at their defaults unless set afterwards.
/// @throws std::invalid_argument for bad options, non-finite Y, sequence lengths not summing to N,
///         or options.latent_dim differing from the kernels' fixed latent dimension Dim.
template <class Scalar, class KernelY = RbfBiasWhite<Scalar>, class KernelX = RbfLinearWhite<Scalar>>
GpModel<Scalar, KernelY, KernelX> make_model(const Matrix<Scalar>& y, const ModelOptions& options = {}) {
  options.validate();
  if (y.rows() < 2 || y.cols() < 1) throw std::invalid_argument("gp::make_model: Y must be N × D with N >= 2");
  if (!y.allFinite()) throw std::invalid_argument("gp::make_model: Y has a non-finite entry");
  if (KernelY::Dim != Eigen::Dynamic && options.latent_dim != KernelY::Dim)
    throw std::invalid_argument("gp::make_model: ModelOptions::latent_dim = " + std::to_string(options.latent_dim) +
                                " but the model type is compiled for latent dimension Dim = " + std::to_string(int(KernelY::Dim)));
  GpModel<Scalar, KernelY, KernelX> m;
  m.y_mean = y.colwise().mean();
  m.y = y.rowwise() - m.y_mean;
  m.x = internal::pca_scores(m.y, options.latent_dim);
  m.dynamics = options.dynamics;
  m.coupling = options.coupling;
  m.sequence_lengths = options.sequence_lengths;
  m.hyperpriors = options.hyperpriors;
  m.first_point_prior = options.first_point_prior;
  if (options.output_scales) m.log_scales.setZero(y.cols());
  const double variance = std::max(double(m.y.squaredNorm()) / double(m.y.size()), 1e-12);
  internal::visit_parts(m.kernel_y, [&](auto& part, int) {
    using P = std::remove_reference_t<decltype(part)>;
    if constexpr (internal::is_rbf<P>::value) part.theta[0] = Scalar(std::log(variance));
    if constexpr (internal::is_white<P>::value) part.theta[0] = Scalar(std::log(1e-2 * variance));
    if constexpr (internal::is_bias<P>::value) part.theta[0] = Scalar(std::log(1e-1 * variance));
  });
  internal::visit_parts(m.kernel_x, [&](auto& part, int) {
    using P = std::remove_reference_t<decltype(part)>;
    if constexpr (internal::is_rbf<P>::value) part.theta[0] = Scalar(std::log(0.2));
    if constexpr (internal::is_linear<P>::value) part.theta[0] = Scalar(std::log(0.1));
    if constexpr (internal::is_white<P>::value) part.theta[0] = Scalar(std::log(1e-2));
  });
  if (options.back_constraint_inverse_width > 0) {
    m.back_inverse_width = Scalar(options.back_constraint_inverse_width);
    const RbfKernel<Scalar> bc(Scalar(1), m.back_inverse_width);
    m.back_kernel = kernel_cross(bc, m.y, m.y);
    Matrix<Scalar> reg = m.back_kernel;
    reg.diagonal().array() += Scalar(1e-6);
    m.back_weights = reg.llt().solve(m.x);
    m.x.noalias() = m.back_kernel * m.back_weights;
  }
  validate_model(m);
  return m;
}

/// GPLVM (eq. 3.2) with GPmat's rbf + bias + white covariance; Dim fixes the latent dimension at
/// compile time (make_gplvm<double, 3>(y, 3)); latent_dim must then equal Dim.
template <class Scalar, int Dim = Eigen::Dynamic>
FixedGpModel<Scalar, Dim> make_gplvm(const Matrix<Scalar>& y, Eigen::Index latent_dim) {
  ModelOptions o;
  o.latent_dim = latent_dim;
  return make_model<Scalar, RbfBiasWhite<Scalar, Dim>, RbfLinearWhite<Scalar, Dim>>(y, o);
}

/// GPDM (eq. 3.3) or, with balanced = true, B-GPDM; sequence_lengths empty = one sequence.
template <class Scalar, int Dim = Eigen::Dynamic>
FixedGpModel<Scalar, Dim> make_gpdm(const Matrix<Scalar>& y, Eigen::Index latent_dim,
                                    std::vector<Eigen::Index> sequence_lengths = {}, bool balanced = false) {
  ModelOptions o;
  o.latent_dim = latent_dim;
  o.dynamics = balanced ? Dynamics::balanced : Dynamics::gpdm;
  o.sequence_lengths = std::move(sequence_lengths);
  return make_model<Scalar, RbfBiasWhite<Scalar, Dim>, RbfLinearWhite<Scalar, Dim>>(y, o);
}

/// LL-GPDM (eq. 3.4): GPDM plus the topology prior; X starts at `initial_x` (e.g. the prior
/// structure's coordinates) when it is non-empty.
template <class Scalar, int Dim = Eigen::Dynamic>
FixedGpModel<Scalar, Dim> make_ll_gpdm(const Matrix<Scalar>& y, TopologyPrior<Scalar> prior, const Matrix<Scalar>& initial_x = {},
                                       std::vector<Eigen::Index> sequence_lengths = {}) {
  ModelOptions o;
  o.latent_dim = prior.dimension() > 0 ? prior.dimension() : (Dim > 0 ? Dim : 3);
  o.dynamics = Dynamics::gpdm;
  o.sequence_lengths = std::move(sequence_lengths);
  auto m = make_model<Scalar, RbfBiasWhite<Scalar, Dim>, RbfLinearWhite<Scalar, Dim>>(y, o);
  if (initial_x.size() > 0) {
    if (initial_x.rows() != m.size() || initial_x.cols() != o.latent_dim)
      throw std::invalid_argument("gp::make_ll_gpdm: initial_x must be N × d");
    m.x = initial_x;
  }
  m.topology = std::move(prior);
  validate_model(m);
  return m;
}

}  // namespace gp
}  // namespace gkc
