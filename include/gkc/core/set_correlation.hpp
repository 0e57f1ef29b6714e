/// @file
/// Correlation of two collections of Gaussians (eq. 5.7) and its gradient, on the SIMD fast path.
///
/// KC(A, B) = Σ_i Σ_j w_i v_j K(a_i, b_j), with w, v the sets' per-kernel weights (1 by default,
/// 1/ω_l for the segment-scaled form of eq. 6.5, 0 for an invisible kernel). Gradients are with
/// respect to the means of A (column i of J_kc_means = ∂KC/∂μ_i) and, optionally, the covariances
/// of an anisotropic A (∂KC/∂Σ_i, the symmetric-matrix convention of correlation.hpp).
///
/// How it is fast: observations B are copied once per call into a padded, chunked workspace; each
/// template kernel a_i is then streamed against the chunks with Eigen array expressions (which
/// vectorise exp without -ffast-math). For an anisotropic a_i the pair's S = Σ_i + σ_j²I is
/// diagonal in a_i's eigenframe U_i, so S⁻¹ and |S| cost a product, one division and one sqrt
/// per pair instead of a 3×3 inverse; a chunk whose observations share one variance (octree
/// leaves of one level) shares those too. No allocation happens once the workspace has grown.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "assert.hpp"
#include "correlation.hpp"
#include "kernel_set.hpp"
#include "simd.hpp"

namespace gkc {

/// Options of the many-pairs correlation.
template <class Scalar>
struct CorrelationOptions {
  /// Pairs whose exponent ½ dᵀ(Σ_a+Σ_b)⁻¹d exceeds this bound contribute nothing. Default ∞:
  /// exact. With a finite bound c each skipped pair is smaller than coef_ij·e^{−c}, so
  /// |KC_cut − KC| ≤ e^{−c} Σ_ij |w_i v_j| coef_ij, where coef_ij = K at zero distance
  /// (c = 10 → ≤ 4.5e-5 of that sum; c = 20 → 2e-9). Against isotropic observations whole
  /// chunks are skipped when their bounding box is beyond the bound, which is where the time is
  /// saved; against anisotropic observations pairs are only masked (same value, no speed-up).
  Scalar cutoff_exponent = std::numeric_limits<Scalar>::infinity();

  void validate() const {
    if (!(cutoff_exponent > Scalar(0)))
      throw std::invalid_argument("CorrelationOptions: cutoff_exponent must be > 0 (infinity for exact)");
  }
};

namespace internal {

constexpr Eigen::Index kChunk = 64;  ///< observations per block (culling, shared variance); a multiple of every packet size.

/// Observations copied into padded chunks: rows of means, variances and the per-observation
/// factor v_j σ_j^n (so that the pair coefficient needs no per-pair work for it), plus per-chunk
/// bounding boxes and a "one variance" flag. Padding kernels have factor 0 and contribute 0.
template <class Scalar, int Dim>
struct PaddedObservations {
  Eigen::Index size = 0;
  Eigen::Index chunks = 0;
  Eigen::Index dim = 0;
  Eigen::Array<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> means;  // dim × padded
  Eigen::Array<Scalar, 1, Eigen::Dynamic> variances;
  Eigen::Array<Scalar, 1, Eigen::Dynamic> factors;
  Eigen::Array<Scalar, Eigen::Dynamic, Eigen::Dynamic> box_lo, box_hi;  // dim × chunks
  Eigen::Array<Scalar, 1, Eigen::Dynamic> max_variance;
  std::vector<char> uniform;  // chunk c has a single variance

  /// Copies obs; with_bounds also computes the per-chunk boxes and largest variances the
  /// cut-off needs.
  void assign(const IsotropicSet<Scalar, Dim>& obs, bool with_bounds) {
    size = obs.size();
    dim = obs.dim();
    chunks = (size + kChunk - 1) / kChunk;
    const Eigen::Index padded = chunks * kChunk;
    grow(means, dim, padded);
    grow(variances, 1, padded);
    grow(factors, 1, padded);
    grow(box_lo, dim, chunks);
    grow(box_hi, dim, chunks);
    grow(max_variance, 1, chunks);
    if (Eigen::Index(uniform.size()) < chunks) uniform.resize(std::size_t(chunks));
    const int n = int(dim);
    for (Eigen::Index d = 0; d < dim; ++d) {
      means.row(d).head(size) = obs.means.row(d).array();
      means.row(d).segment(size, padded - size).setZero();
    }
    variances.head(size) = obs.variances;
    variances.segment(size, padded - size).setOnes();
    // v_j σ_j^n, evaluated in place (no temporary array): √σ² once if n is odd, then σ² ⌊n/2⌋ times.
    if (n % 2) factors.head(size) = obs.weights * obs.variances.sqrt();
    else factors.head(size) = obs.weights;
    for (int k = 0; k < n / 2; ++k) factors.head(size) *= obs.variances;
    factors.segment(size, padded - size).setZero();
    for (Eigen::Index c = 0; c < chunks; ++c) {
      const Eigen::Index begin = c * kChunk;
      uniform[std::size_t(c)] =
          begin + kChunk <= size && (variances.template segment<kChunk>(begin) == variances[begin]).all() ? 1 : 0;
    }
    // The bounding boxes serve only the cut-off, and were half of this function's time (six
    // reductions per chunk): computed only when asked for.
    if (!with_bounds) return;
    for (Eigen::Index c = 0; c < chunks; ++c) {
      const Eigen::Index begin = c * kChunk, len = std::min(kChunk, size - begin);
      for (Eigen::Index d = 0; d < dim; ++d) {
        box_lo(d, c) = means.row(d).segment(begin, len).minCoeff();
        box_hi(d, c) = means.row(d).segment(begin, len).maxCoeff();
      }
      max_variance[c] = variances.segment(begin, len).maxCoeff();
    }
  }

  template <class A>
  static void grow(A& a, Eigen::Index rows, Eigen::Index cols) {
    if (a.rows() != rows || a.cols() < cols) a.resize(rows, std::max(cols, a.cols()));
  }

  /// Lower bound of |a − b|² over the observations of chunk c.
  template <class V>
  Scalar box_distance_sq(Eigen::Index c, const V& a) const {
    Scalar d2 = 0;
    for (Eigen::Index d = 0; d < dim; ++d) {
      const Scalar gap = std::max({box_lo(d, c) - a[d], a[d] - box_hi(d, c), Scalar(0)});
      d2 += gap * gap;
    }
    return d2;
  }
};

/// Anisotropic observations for the aniso–aniso path, 3-D: the six distinct entries of each Σ_j
/// and the factor v_j √|Σ_j|.
template <class Scalar>
struct PaddedAnisotropicObservations3 {
  Eigen::Index size = 0, chunks = 0;
  Eigen::Array<Scalar, 3, Eigen::Dynamic, Eigen::RowMajor> means;
  Eigen::Array<Scalar, 6, Eigen::Dynamic, Eigen::RowMajor> cov;  // xx yy zz xy xz yz
  Eigen::Array<Scalar, 1, Eigen::Dynamic> factors;

  void assign(const AnisotropicSet<Scalar, 3>& obs) {
    size = obs.size();
    chunks = (size + kChunk - 1) / kChunk;
    const Eigen::Index padded = chunks * kChunk;
    if (means.cols() < padded) {
      means.resize(3, padded);
      cov.resize(6, padded);
      factors.resize(padded);
    }
    for (Eigen::Index j = 0; j < padded; ++j) {
      if (j < size) {
        const auto& S = obs.covariance(j);
        means.col(j) = obs.means.col(j).array();
        cov.col(j) << S(0, 0), S(1, 1), S(2, 2), S(0, 1), S(0, 2), S(1, 2);
        factors[j] = obs.weights[j] * std::sqrt(obs.eigenvalues(j).prod());
      } else {
        means.col(j).setZero();
        cov.col(j) << 1, 1, 1, 0, 0, 0;
        factors[j] = 0;
      }
    }
  }
};

}  // namespace internal

/// Reusable scratch space for the many-pairs correlation: grows to the largest observation set
/// seen and is then reused, so repeated calls (an optimiser's iterations) do not allocate.
/// Not thread-safe: one workspace per thread.
template <class Scalar, int Dim>
struct CorrelationWorkspace {
  internal::PaddedObservations<Scalar, Dim> iso;
  internal::PaddedAnisotropicObservations3<Scalar> aniso3;
};

namespace internal {

template <class Scalar, int Dim>
CorrelationWorkspace<Scalar, Dim>& thread_workspace() {
  thread_local CorrelationWorkspace<Scalar, Dim> ws;
  return ws;
}

template <class A, class B>
void check_sets(const A& a, const B& b) {
  if (a.size() > 0 && b.size() > 0 && a.dim() != b.dim())
    throw std::invalid_argument("correlation: collections have dimensions " + std::to_string(a.dim()) + " and " +
                                std::to_string(b.dim()));
  if (a.weights.size() != a.size() || b.weights.size() != b.size())
    throw std::invalid_argument("correlation: a collection's weights do not match its size");
}

template <class Scalar, int Dim>
void prepare_gradient(MeansMatrix<Scalar, Dim>* J, Eigen::Index dim, Eigen::Index m) {
  if (!J) return;
  if (J->rows() != dim || J->cols() != m) J->resize(dim, m);
  J->setZero();
}

/// Packets per step of the many-pairs loops. Each step's statements are written once per packet
/// side by side, so that kU independent dependency chains (≈90 cycles each: rsqrt estimate,
/// Newton step, 2^x) overlap in the out-of-order window; measured on Zen 4, 4 packets run the
/// aniso–iso loop 1.35× faster than 2 and 1.5× faster than 1.
constexpr int kU = 4;
static_assert(kChunk % (kU * 16) == 0, "a chunk holds whole steps of the widest packets");

/// y^N for a packet from y and ρ = y²: ρ^{⌊N/2⌋}, times y if N is odd.
template <int N, class P>
P power_from_square(const P& y, const P& rho) {
  if constexpr (N == 1) {
    return y;
  } else {
    P p = rho;
    for (int k = 1; k < N / 2; ++k) p = pmul(p, rho);
    if constexpr (N % 2 == 1) p = pmul(p, y);
    return p;
  }
}

/// log₂e / 8: the scale α² folded into the template's frame (see aniso_iso) and offsets (iso_iso).
template <class Scalar>
constexpr Scalar kExponentScale = Scalar(1.44269504088896340735992468100189214) / Scalar(8);

/// Aniso template (in eigenframes) × isotropic observations, fixed Dim. Returns Σ_ij w_i v_j K_ij
/// and the template's mean gradients (and, if asked, covariance gradients).
///
/// Per pair, in a_i's eigenframe U: e = Uᵀ(μ_b − μ_a), t_k = λ_k + σ_b², q = Σ e_k²/t_k and
/// K = C_i f_j |S|^{-1/2} e^{−q/2}, with C_i = w_i (2π)^{n/2} √|Σ_a| and f_j = v_j σ_b^n.
/// The loop computes scaled quantities so that every constant is folded into the template:
///   y = 2/√Π t (ptwo_rsqrt), ρ = y² = 4/Π t, w_k = ρ Π_{m≠k} t_m = 4/t_k,
///   ẽ = α e with α² = log₂e/8 (α folded into U and Uᵀμ_a),
///   v'_k = w_k ẽ_k = 4α e_k/t_k,   −Σ v'_k ẽ_k = −4α² q = −(log₂e/2) q,
///   K̃ = f_j y 2^{−Σ v'ẽ} = 2 f_j |S|^{-1/2} e^{−q/2}, so K = (C_i/2) K̃.
/// So a pair costs one rsqrt estimate, one 2^x and about forty multiply-adds, no division.
template <bool kCut, bool kGrad, bool kCov, class Scalar, int Dim>
Scalar aniso_iso(const AnisotropicSet<Scalar, Dim>& a, const PaddedObservations<Scalar, Dim>& obs, Scalar cutoff,
                 MeansMatrix<Scalar, Dim>* J_means, std::vector<Eigen::Matrix<Scalar, Dim, Dim>>* J_cov) {
  static_assert(Dim > 0, "fast path needs a compile-time dimension");
  GKC_ASSERT(kGrad == (J_means != nullptr || J_cov != nullptr) && kCov == (J_cov != nullptr), "aniso_iso: flags");
  using V = Simd<Scalar>;
  using P = typename V::P;
  using Vector = Eigen::Matrix<Scalar, Dim, 1>;
  using Matrix = Eigen::Matrix<Scalar, Dim, Dim>;
  constexpr int W = V::size;
  constexpr int kOuter = Dim * (Dim + 1) / 2;
  const Scalar norm = std::pow(two_pi<Scalar>(), Scalar(Dim) / Scalar(2));
  const Scalar alpha = std::sqrt(kExponentScale<Scalar>);
  const Scalar* mrow[Dim];
  for (int m = 0; m < Dim; ++m) mrow[m] = obs.means.row(m).data();
  const Scalar* var = obs.variances.data();
  const Scalar* fac = obs.factors.data();
  const P zero = V::set(0);
  // Cut pairs with q > 2c, i.e. −Σ v'ẽ < −(log₂e/2)·2c.
  const P cut_bound = V::set(-Scalar(8) * kExponentScale<Scalar> * cutoff);
  Scalar total = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (a.weights[i] == Scalar(0)) continue;  // invisible: contributes nothing, gradient 0
    const Matrix& U = a.frame(i);
    const Vector& lam = a.eigenvalues(i);
    const Vector mu = a.means.col(i);
    const Vector c = alpha * (U.transpose() * mu);
    const Scalar half_Ci = Scalar(0.5) * a.weights[i] * norm * std::sqrt(lam.prod());
    const Scalar lam_max = lam.maxCoeff();
    P Uk[Dim][Dim], lamk[Dim], minus_c[Dim];
    for (int k = 0; k < Dim; ++k) {
      for (int m = 0; m < Dim; ++m) Uk[k][m] = V::set(alpha * U(m, k));
      lamk[k] = V::set(lam[k]);
      minus_c[k] = V::set(-c[k]);
    }
    P acc_value = zero, acc_g[Dim], acc_w[Dim], acc_outer[kOuter];
    for (int k = 0; k < Dim; ++k) acc_g[k] = acc_w[k] = zero;
    for (auto& x : acc_outer) x = zero;

    for (Eigen::Index ch = 0; ch < obs.chunks; ++ch) {
      if (kCut && Scalar(0.5) * obs.box_distance_sq(ch, mu) / (lam_max + obs.max_variance[ch]) > cutoff) continue;
      const bool uniform = obs.uniform[std::size_t(ch)] != 0;
      P u_w[Dim], u_y = zero;
      if (uniform) {
        // One variance in this chunk (an octree level): w_k and y are per-chunk constants.
        const Scalar s = var[ch * kChunk];
        Scalar prod = 1;
        for (int k = 0; k < Dim; ++k) prod *= lam[k] + s, u_w[k] = V::set(Scalar(4) / (lam[k] + s));
        u_y = V::set(Scalar(2) / std::sqrt(prod));
      }
      // The block body, instantiated for the shared-variance and per-observation cases so that
      // neither carries the other's registers.
      auto block = [&](auto uniform_tag) {
        constexpr bool kUniform = decltype(uniform_tag)::value;
        // kU packets per step, statement by statement (see kU).
        for (Eigen::Index off0 = ch * kChunk; off0 < (ch + 1) * kChunk; off0 += kU * W) {
          P e[kU][Dim], w[kU][Dim], y[kU], v[kU][Dim], nq[kU], K[kU];
          for (int k = 0; k < Dim; ++k)
            for (int u = 0; u < kU; ++u) {
              e[u][k] = minus_c[k];
              for (int m = 0; m < Dim; ++m) e[u][k] = pmadd(Uk[k][m], V::load(mrow[m] + off0 + u * W), e[u][k]);
            }
          if constexpr (kUniform) {
            for (int u = 0; u < kU; ++u) {
              for (int k = 0; k < Dim; ++k) w[u][k] = u_w[k];
              y[u] = u_y;
            }
          } else {
            // prefix[k] = Π_{m<k} t_m; w_k = ρ prefix[k] Π_{m>k} t_m, the suffix built backwards.
            P t[kU][Dim], prefix[kU][Dim], suffix[kU];
            for (int u = 0; u < kU; ++u) {
              const P s = V::load(var + off0 + u * W);
              for (int k = 0; k < Dim; ++k) t[u][k] = padd(s, lamk[k]);
            }
            for (int u = 0; u < kU; ++u) prefix[u][0] = t[u][0];
            for (int k = 1; k < Dim; ++k)
              for (int u = 0; u < kU; ++u) prefix[u][k] = pmul(prefix[u][k - 1], t[u][k]);
            for (int u = 0; u < kU; ++u) y[u] = ptwo_rsqrt(prefix[u][Dim - 1]);
            for (int u = 0; u < kU; ++u) suffix[u] = pmul(y[u], y[u]);  // ρ
            for (int k = Dim - 1; k >= 1; --k)
              for (int u = 0; u < kU; ++u) w[u][k] = pmul(prefix[u][k - 1], suffix[u]), suffix[u] = pmul(suffix[u], t[u][k]);
            for (int u = 0; u < kU; ++u) w[u][0] = suffix[u];
          }
          for (int k = 0; k < Dim; ++k)
            for (int u = 0; u < kU; ++u) v[u][k] = pmul(w[u][k], e[u][k]);
          for (int u = 0; u < kU; ++u) nq[u] = pnmadd(v[u][0], e[u][0], zero);
          for (int k = 1; k < Dim; ++k)
            for (int u = 0; u < kU; ++u) nq[u] = pnmadd(v[u][k], e[u][k], nq[u]);
          for (int u = 0; u < kU; ++u) K[u] = pmul(pmul(V::load(fac + off0 + u * W), y[u]), pexp2(nq[u]));
          for (int u = 0; u < kU; ++u) {
            if constexpr (kCut)
              K[u] = Eigen::internal::pselect(Eigen::internal::pcmp_lt(nq[u], cut_bound), zero, K[u]);
            acc_value = padd(acc_value, K[u]);
            if constexpr (kGrad)
              for (int k = 0; k < Dim; ++k) acc_g[k] = pmadd(K[u], v[u][k], acc_g[k]);
            if constexpr (kCov) {
              int p = 0;
              for (int k = 0; k < Dim; ++k) {
                acc_w[k] = pmadd(K[u], w[u][k], acc_w[k]);
                const P Kv = pmul(K[u], v[u][k]);
                for (int l = k; l < Dim; ++l) acc_outer[p] = pmadd(Kv, v[u][l], acc_outer[p]), ++p;
              }
            }
          }
        }
      };
      if (uniform)
        block(std::true_type{});
      else
        block(std::false_type{});
    }
    const Scalar value_i = half_Ci * V::sum(acc_value);
    total += value_i;
    // Undo the scaling: Σ K e_k/t_k = (C_i/2)/(4α) Σ K̃ v'_k, Σ K/t_k = (C_i/2)/4 Σ K̃ w_k.
    const Scalar to_v = half_Ci / (Scalar(4) * alpha);
    if (J_means) {
      // ∂K/∂μ_a = K S⁻¹(μ_b − μ_a) = K U diag(1/t) e.
      Vector g;
      for (int k = 0; k < Dim; ++k) g[k] = to_v * V::sum(acc_g[k]);
      J_means->col(i) = U * g;
    }
    if (J_cov) {
      // ∂K/∂Σ_a = ½K(Σ_a⁻¹ − S⁻¹ + u uᵀ), in the eigenframe diag(1/λ − 1/t) + v vᵀ.
      Matrix G;
      int p = 0;
      const Scalar to_vv = to_v / (Scalar(4) * alpha);
      for (int k = 0; k < Dim; ++k)
        for (int l = k; l < Dim; ++l) G(k, l) = G(l, k) = to_vv * V::sum(acc_outer[p++]);
      for (int k = 0; k < Dim; ++k) G(k, k) += value_i / lam[k] - half_Ci / Scalar(4) * V::sum(acc_w[k]);
      (*J_cov)[std::size_t(i)] = Scalar(0.5) * U * G * U.transpose();
    }
  }
  return total;
}

/// Isotropic template × isotropic observations (eq. 5.3 per pair), fixed Dim: with
/// s = σ_a² + σ_b² and d = μ_b − μ_a, K = w v (2π σ_a² σ_b² / s)^{n/2} e^{−|d|²/(2s)}.
/// Scaled as in aniso_iso: d̃ = α d, y = 2/√s, ρ = y² = 4/s, −|d̃|²ρ = −(log₂e/2)|d|²/s, and
/// K̃ = f_j y^n 2^{−|d̃|²ρ} = 2^n K / C_i with C_i = w_i (2π σ_a²)^{n/2}, f_j = v_j σ_b^n.
template <bool kCut, bool kGrad, bool kVar, class Scalar, int Dim>
Scalar iso_iso(const IsotropicSet<Scalar, Dim>& a, const PaddedObservations<Scalar, Dim>& obs, Scalar cutoff,
               MeansMatrix<Scalar, Dim>* J_means, Eigen::Array<Scalar, 1, Eigen::Dynamic>* J_var) {
  static_assert(Dim > 0, "fast path needs a compile-time dimension");
  using V = Simd<Scalar>;
  using P = typename V::P;
  constexpr int W = V::size;
  const Scalar norm = std::pow(two_pi<Scalar>(), Scalar(Dim) / Scalar(2));
  const Scalar alpha = std::sqrt(kExponentScale<Scalar>);
  const Scalar beta = Scalar(4) * kExponentScale<Scalar>;  // log₂e/2: nq = −β|d|²/s
  const Scalar* mrow[Dim];
  for (int m = 0; m < Dim; ++m) mrow[m] = obs.means.row(m).data();
  const Scalar* var = obs.variances.data();
  const Scalar* fac = obs.factors.data();
  const P zero = V::set(0), alpha_p = V::set(alpha), n_beta = V::set(Scalar(Dim) * beta);
  const P cut_bound = V::set(-Scalar(2) * beta * cutoff);
  Scalar total = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (a.weights[i] == Scalar(0)) continue;
    const Scalar sa = a.variances[i];
    const Eigen::Matrix<Scalar, Dim, 1> mu = a.means.col(i);
    P minus_mu[Dim];
    for (int k = 0; k < Dim; ++k) minus_mu[k] = V::set(-alpha * mu[k]);
    const Scalar Ci = a.weights[i] * norm * std::pow(sa, Scalar(Dim) / Scalar(2)) / Scalar(1 << Dim);
    const P sap = V::set(sa);
    P acc_value = zero, acc_var = zero, acc_g[Dim];
    for (auto& x : acc_g) x = zero;
    for (Eigen::Index ch = 0; ch < obs.chunks; ++ch) {
      if (kCut && Scalar(0.5) * obs.box_distance_sq(ch, mu) / (sa + obs.max_variance[ch]) > cutoff) continue;
      // kU packets per step, statement by statement (see aniso_iso).
      for (Eigen::Index off0 = ch * kChunk; off0 < (ch + 1) * kChunk; off0 += kU * W) {
        P d[kU][Dim], nd2[kU], y[kU], rho[kU], nq[kU], K[kU];
        for (int u = 0; u < kU; ++u) {
          d[u][0] = pmadd(V::load(mrow[0] + off0 + u * W), alpha_p, minus_mu[0]);
          nd2[u] = pnmadd(d[u][0], d[u][0], zero);
        }
        for (int k = 1; k < Dim; ++k)
          for (int u = 0; u < kU; ++u)
            d[u][k] = pmadd(V::load(mrow[k] + off0 + u * W), alpha_p, minus_mu[k]), nd2[u] = pnmadd(d[u][k], d[u][k], nd2[u]);
        for (int u = 0; u < kU; ++u) y[u] = ptwo_rsqrt(padd(V::load(var + off0 + u * W), sap));
        for (int u = 0; u < kU; ++u) rho[u] = pmul(y[u], y[u]), nq[u] = pmul(nd2[u], rho[u]);
        for (int u = 0; u < kU; ++u)
          K[u] = pmul(pmul(V::load(fac + off0 + u * W), power_from_square<Dim>(y[u], rho[u])), pexp2(nq[u]));
        for (int u = 0; u < kU; ++u) {
          if constexpr (kCut) K[u] = Eigen::internal::pselect(Eigen::internal::pcmp_lt(nq[u], cut_bound), zero, K[u]);
          acc_value = padd(acc_value, K[u]);
          if constexpr (kGrad) {
            const P Kr = pmul(K[u], rho[u]);
            for (int k = 0; k < Dim; ++k) acc_g[k] = pmadd(Kr, d[u][k], acc_g[k]);
            if constexpr (kVar) acc_var = pmadd(Kr, padd(nq[u], n_beta), acc_var);
          }
        }
      }
    }
    const Scalar value_i = Ci * V::sum(acc_value);
    total += value_i;
    // Σ K d_k/s = C_i/(4α) Σ K̃ρ d̃_k.
    if (J_means)
      for (int k = 0; k < Dim; ++k) (*J_means)(k, i) = Ci / (Scalar(4) * alpha) * V::sum(acc_g[k]);
    // ∂K/∂σ_a² = ½K(n/σ_a² − n/s + |d|²/s²), and Σ K(|d|²/s − n)/s = −C_i/(4β) Σ K̃ρ(nq + nβ).
    if (J_var) (*J_var)[i] = Scalar(0.5) * (Scalar(Dim) * value_i / sa - Ci / (Scalar(4) * beta) * V::sum(acc_var));
  }
  return total;
}

/// Calls f(cut, grad, shape) with integral_constant<bool> arguments for the run-time flags, so
/// the hot loops are compiled once per combination and a value-only call carries no gradient
/// registers. A shape gradient implies a mean gradient: 2 × 3 instantiations, not 8.
template <class F>
auto dispatch_modes(bool cut, bool grad, bool shape, F&& f) {
  using T = std::true_type;
  using N = std::false_type;
  if (cut) return shape ? f(T{}, T{}, T{}) : grad ? f(T{}, T{}, N{}) : f(T{}, N{}, N{});
  return shape ? f(N{}, T{}, T{}) : grad ? f(N{}, T{}, N{}) : f(N{}, N{}, N{});
}

/// Anisotropic × anisotropic in 3-D: S = Σ_a + Σ_b per pair through its cofactor matrix A
/// (S⁻¹ = A/|S|), scaled as in aniso_iso: d̃ = α(μ_b − μ_a), y = 2/√|S|, ρ = y² = 4/|S|,
/// u' = ρ A d̃ = 4α S⁻¹d, −u'·d̃ = −(log₂e/2) dᵀS⁻¹d, and K = (C_i/2) f_j y 2^{−u'·d̃} with
/// C_i = w_i (2π)^{3/2} √|Σ_a| and f_j = v_j √|Σ_j|.
template <bool kCut, class Scalar>
Scalar aniso_aniso3(const AnisotropicSet<Scalar, 3>& a, const PaddedAnisotropicObservations3<Scalar>& obs,
                    Scalar cutoff, MeansMatrix<Scalar, 3>* J_means) {
  using V = Simd<Scalar>;
  using P = typename V::P;
  constexpr int W = V::size;
  const Scalar norm = std::pow(two_pi<Scalar>(), Scalar(1.5));
  const Scalar alpha = std::sqrt(kExponentScale<Scalar>);
  const P zero = V::set(0), alpha_p = V::set(alpha);
  const P cut_bound = V::set(-Scalar(8) * kExponentScale<Scalar> * cutoff);
  const Scalar* mrow[3] = {obs.means.row(0).data(), obs.means.row(1).data(), obs.means.row(2).data()};
  const Scalar* crow[6];
  for (int k = 0; k < 6; ++k) crow[k] = obs.cov.row(k).data();
  const Scalar* fac = obs.factors.data();
  Scalar total = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (a.weights[i] == Scalar(0)) continue;
    const auto& Sa = a.covariance(i);
    const Eigen::Matrix<Scalar, 3, 1> mu = a.means.col(i);
    const Scalar half_Ci = Scalar(0.5) * a.weights[i] * norm * std::sqrt(a.eigenvalues(i).prod());
    const Scalar sa[6] = {Sa(0, 0), Sa(1, 1), Sa(2, 2), Sa(0, 1), Sa(0, 2), Sa(1, 2)};
    P sap[6], minus_mu[3];
    for (int k = 0; k < 6; ++k) sap[k] = V::set(sa[k]);
    for (int k = 0; k < 3; ++k) minus_mu[k] = V::set(-alpha * mu[k]);
    P acc_value = zero, acc_g[3] = {zero, zero, zero};
    for (Eigen::Index off0 = 0; off0 < obs.chunks * kChunk; off0 += kU * W) {
      P S[kU][6], A[kU][6], det[kU], y[kU], d[kU][3], u[kU][3], nq[kU], K[kU];
      for (int k = 0; k < 6; ++k)
        for (int x = 0; x < kU; ++x) S[x][k] = padd(V::load(crow[k] + off0 + x * W), sap[k]);
      for (int x = 0; x < kU; ++x) {
        // xx yy zz xy xz yz → cofactors 00 11 22 01 02 12.
        const P* s = S[x];
        A[x][0] = pnmadd(s[5], s[5], pmul(s[1], s[2]));
        A[x][1] = pnmadd(s[4], s[4], pmul(s[0], s[2]));
        A[x][2] = pnmadd(s[3], s[3], pmul(s[0], s[1]));
        A[x][3] = pnmadd(s[3], s[2], pmul(s[4], s[5]));
        A[x][4] = pnmadd(s[4], s[1], pmul(s[3], s[5]));
        A[x][5] = pnmadd(s[0], s[5], pmul(s[3], s[4]));
        det[x] = pmadd(s[4], A[x][4], pmadd(s[3], A[x][3], pmul(s[0], A[x][0])));
      }
      for (int x = 0; x < kU; ++x) y[x] = ptwo_rsqrt(det[x]);
      for (int k = 0; k < 3; ++k)
        for (int x = 0; x < kU; ++x) d[x][k] = pmadd(V::load(mrow[k] + off0 + x * W), alpha_p, minus_mu[k]);
      for (int x = 0; x < kU; ++x) {
        const P rho = pmul(y[x], y[x]);
        const P* c = A[x];
        u[x][0] = pmul(rho, pmadd(c[4], d[x][2], pmadd(c[3], d[x][1], pmul(c[0], d[x][0]))));
        u[x][1] = pmul(rho, pmadd(c[5], d[x][2], pmadd(c[1], d[x][1], pmul(c[3], d[x][0]))));
        u[x][2] = pmul(rho, pmadd(c[2], d[x][2], pmadd(c[5], d[x][1], pmul(c[4], d[x][0]))));
        nq[x] = pnmadd(u[x][2], d[x][2], pnmadd(u[x][1], d[x][1], pnmadd(u[x][0], d[x][0], zero)));
      }
      for (int x = 0; x < kU; ++x) K[x] = pmul(pmul(V::load(fac + off0 + x * W), y[x]), pexp2(nq[x]));
      for (int x = 0; x < kU; ++x) {
        if constexpr (kCut) K[x] = Eigen::internal::pselect(Eigen::internal::pcmp_lt(nq[x], cut_bound), zero, K[x]);
        acc_value = padd(acc_value, K[x]);
        if (J_means)
          for (int k = 0; k < 3; ++k) acc_g[k] = pmadd(K[x], u[x][k], acc_g[k]);
      }
    }
    total += half_Ci * V::sum(acc_value);
    // ∂K/∂μ_a = K S⁻¹(μ_b − μ_a) = K u'/(4α).
    if (J_means)
      for (int k = 0; k < 3; ++k) (*J_means)(k, i) = half_Ci / (Scalar(4) * alpha) * V::sum(acc_g[k]);
  }
  return total;
}

/// Any pair of sets through the pairwise closed form: the path for Eigen::Dynamic dimensions and
/// for aniso–aniso outside 3-D. Correct, not fast.
template <class A, class B>
typename A::Scalar generic_sets(const A& a, const B& b, typename A::Scalar cutoff,
                                MeansMatrix<typename A::Scalar, A::Dim>* J_means) {
  using Scalar = typename A::Scalar;
  Scalar total = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (a.weights[i] == Scalar(0)) continue;
    const auto ka = a.kernel(i);
    for (Eigen::Index j = 0; j < b.size(); ++j) {
      const auto kb = b.kernel(j);
      const auto g = correlation_and_gradient(ka, kb);
      const Scalar k0 = g.value;
      if (std::isfinite(double(cutoff))) {
        // The pair's exponent ½dᵀS⁻¹d, recovered from d_mean_a = −K S⁻¹d.
        if (k0 == Scalar(0)) continue;
        if (Scalar(-0.5) * (ka.mean() - kb.mean()).dot(g.d_mean_a) / k0 > cutoff) continue;
      }
      const Scalar w = a.weights[i] * b.weights[j];
      total += w * k0;
      if (J_means) J_means->col(i) += w * g.d_mean_a;
    }
  }
  return total;
}

}  // namespace internal

// ---------------------------------------------------------------------------------------------
// Public entry points. Each validates sizes and dimensions (O(1)) and runs the fast path; the
// kernels' own values were validated when the sets were built.

/// Eq. 5.7 for a GSoG template A against a SoG observation B, with optional gradients:
/// J_kc_means (Dim × |A|) = ∂KC/∂μ_i, J_kc_covariances (|A| matrices) = ∂KC/∂Σ_i.
template <class Scalar, int Dim>
Scalar correlation(const AnisotropicSet<Scalar, Dim>& a, const IsotropicSet<Scalar, Dim>& b,
                   CorrelationWorkspace<Scalar, Dim>& ws, const CorrelationOptions<Scalar>& options = {},
                   MeansMatrix<Scalar, Dim>* J_kc_means = nullptr,
                   std::vector<Eigen::Matrix<Scalar, Dim, Dim>>* J_kc_covariances = nullptr) {
  internal::check_sets(a, b);
  options.validate();
  internal::prepare_gradient(J_kc_means, a.dim(), a.size());
  if (J_kc_covariances) {
    // Zeroed every call: kernels with weight 0 are skipped and must not keep a stale gradient.
    J_kc_covariances->resize(std::size_t(a.size()));
    for (auto& m : *J_kc_covariances) m.setZero(a.dim(), a.dim());
  }
  if (a.empty() || b.empty()) return Scalar(0);
  if constexpr (Dim == Eigen::Dynamic) {
    if (J_kc_covariances) throw std::invalid_argument("correlation: covariance gradient needs a fixed Dim");
    return internal::generic_sets(a, b, options.cutoff_exponent, J_kc_means);
  } else {
    ws.iso.assign(b, std::isfinite(options.cutoff_exponent));
    return internal::dispatch_modes(std::isfinite(options.cutoff_exponent), J_kc_means || J_kc_covariances,
                               J_kc_covariances != nullptr, [&](auto cut, auto grad, auto cov) {
                                 return internal::aniso_iso<decltype(cut)::value, decltype(grad)::value,
                                                            decltype(cov)::value>(
                                     a, ws.iso, options.cutoff_exponent, J_kc_means, J_kc_covariances);
                               });
  }
}

/// Eq. 5.7 for two SoGs (eq. 5.3 per pair), with optional J_kc_means and J_kc_variances
/// (∂KC/∂σ_i² for each kernel of A).
template <class Scalar, int Dim>
Scalar correlation(const IsotropicSet<Scalar, Dim>& a, const IsotropicSet<Scalar, Dim>& b,
                   CorrelationWorkspace<Scalar, Dim>& ws, const CorrelationOptions<Scalar>& options = {},
                   MeansMatrix<Scalar, Dim>* J_kc_means = nullptr,
                   Eigen::Array<Scalar, 1, Eigen::Dynamic>* J_kc_variances = nullptr) {
  internal::check_sets(a, b);
  options.validate();
  internal::prepare_gradient(J_kc_means, a.dim(), a.size());
  if (J_kc_variances) J_kc_variances->setZero(a.size());
  if (a.empty() || b.empty()) return Scalar(0);
  if constexpr (Dim == Eigen::Dynamic) {
    if (J_kc_variances) throw std::invalid_argument("correlation: variance gradient needs a fixed Dim");
    return internal::generic_sets(a, b, options.cutoff_exponent, J_kc_means);
  } else {
    ws.iso.assign(b, std::isfinite(options.cutoff_exponent));
    return internal::dispatch_modes(std::isfinite(options.cutoff_exponent), J_kc_means || J_kc_variances,
                               J_kc_variances != nullptr, [&](auto cut, auto grad, auto var) {
                                 return internal::iso_iso<decltype(cut)::value, decltype(grad)::value,
                                                          decltype(var)::value>(
                                     a, ws.iso, options.cutoff_exponent, J_kc_means, J_kc_variances);
                               });
  }
}

/// Eq. 5.7 for two GSoGs, with optional J_kc_means.
template <class Scalar, int Dim>
Scalar correlation(const AnisotropicSet<Scalar, Dim>& a, const AnisotropicSet<Scalar, Dim>& b,
                   CorrelationWorkspace<Scalar, Dim>& ws, const CorrelationOptions<Scalar>& options = {},
                   MeansMatrix<Scalar, Dim>* J_kc_means = nullptr) {
  internal::check_sets(a, b);
  options.validate();
  internal::prepare_gradient(J_kc_means, a.dim(), a.size());
  if (a.empty() || b.empty()) return Scalar(0);
  if constexpr (Dim == 3) {
    ws.aniso3.assign(b);
    return std::isinf(options.cutoff_exponent)
               ? internal::aniso_aniso3<false>(a, ws.aniso3, options.cutoff_exponent, J_kc_means)
               : internal::aniso_aniso3<true>(a, ws.aniso3, options.cutoff_exponent, J_kc_means);
  } else {
    (void)ws;
    return internal::generic_sets(a, b, options.cutoff_exponent, J_kc_means);
  }
}

/// A SoG template against a GSoG observation: each isotropic template kernel is treated as
/// Σ = σ²I on the aniso–aniso path (exact, eq. 5.4 degenerates to 5.2). Converts the template
/// per call (allocates): not meant for an optimiser's inner loop — keep an AnisotropicSet instead.
template <class Scalar, int Dim>
Scalar correlation(const IsotropicSet<Scalar, Dim>& a, const AnisotropicSet<Scalar, Dim>& b,
                   CorrelationWorkspace<Scalar, Dim>& ws, const CorrelationOptions<Scalar>& options = {},
                   MeansMatrix<Scalar, Dim>* J_kc_means = nullptr) {
  internal::check_sets(a, b);
  AnisotropicSet<Scalar, Dim> as(a.dim());
  for (Eigen::Index i = 0; i < a.size(); ++i)
    as.push_back(Anisotropic<Scalar, Dim>(a.kernel(i)), a.weights[i]);
  return correlation(as, b, ws, options, J_kc_means);
}

/// Gradient of a mixed template's correlation: one block per kind of kernel.
template <class Scalar, int Dim>
struct MixedMeansGradient {
  MeansMatrix<Scalar, Dim> isotropic;    ///< ∂KC/∂μ of A.isotropic, Dim × |A.isotropic|
  MeansMatrix<Scalar, Dim> anisotropic;  ///< ∂KC/∂μ of A.anisotropic
};

/// Eq. 5.7 for mixed collections (Fig. 5.3 d): the sum over the four kinds of pair.
template <class Scalar, int Dim, class B>
Scalar correlation(const MixedSet<Scalar, Dim>& a, const B& b, CorrelationWorkspace<Scalar, Dim>& ws,
                   const CorrelationOptions<Scalar>& options = {},
                   MixedMeansGradient<Scalar, Dim>* J_kc_means = nullptr) {
  MeansMatrix<Scalar, Dim> J_iso, J_aniso;
  Scalar total = correlation(a.isotropic, b, ws, options, J_kc_means ? &J_iso : nullptr) +
                 correlation(a.anisotropic, b, ws, options, J_kc_means ? &J_aniso : nullptr);
  if (J_kc_means) {
    J_kc_means->isotropic = J_iso;
    J_kc_means->anisotropic = J_aniso;
  }
  return total;
}
template <class Scalar, int Dim, class A,
          std::enable_if_t<!std::is_same<A, MixedSet<Scalar, Dim>>::value, int> = 0>
Scalar correlation(const A& a, const MixedSet<Scalar, Dim>& b, CorrelationWorkspace<Scalar, Dim>& ws,
                   const CorrelationOptions<Scalar>& options = {}, MeansMatrix<Scalar, Dim>* J_kc_means = nullptr) {
  MeansMatrix<Scalar, Dim> J2;
  const Scalar total = correlation(a, b.isotropic, ws, options, J_kc_means) +
                       correlation(a, b.anisotropic, ws, options, J_kc_means ? &J2 : nullptr);
  if (J_kc_means) *J_kc_means += J2;
  return total;
}
template <class Scalar, int Dim>
Scalar correlation(const MixedSet<Scalar, Dim>& a, const MixedSet<Scalar, Dim>& b,
                   CorrelationWorkspace<Scalar, Dim>& ws, const CorrelationOptions<Scalar>& options = {},
                   MixedMeansGradient<Scalar, Dim>* J_kc_means = nullptr) {
  MixedMeansGradient<Scalar, Dim> J2;
  const Scalar total = correlation(a, b.isotropic, ws, options, J_kc_means) +
                       correlation(a, b.anisotropic, ws, options, J_kc_means ? &J2 : nullptr);
  if (J_kc_means) {
    J_kc_means->isotropic += J2.isotropic;
    J_kc_means->anisotropic += J2.anisotropic;
  }
  return total;
}

/// Convenience overload with a per-thread workspace (allocates only when it grows).
template <class A, class B, std::enable_if_t<internal::is_kernel_set<A>::value, int> = 0>
typename A::Scalar correlation(const A& a, const B& b) {
  return correlation(a, b, internal::thread_workspace<typename A::Scalar, A::Dim>());
}

}  // namespace gkc
