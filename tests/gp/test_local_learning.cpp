#include <catch2/catch.hpp>
#include <gkc/gp/local_learning.hpp>

#include "gp_test_data.hpp"

namespace {

// LL-GPDM on two cycles of a ring, patches of the 9 ring-nearest points (a topology neighbourhood).
gkc::gp::GpModel<double> ring_model(Eigen::Index n = 40) {
  const Eigen::MatrixXd y = gp_test::curve_data(n, 6, 0.05, 3, nullptr, double(n) / 2);
  auto m = gkc::gp::make_ll_gpdm<double>(y, gkc::gp::make_topology_prior(gp_test::ring_weights(n, 3), 1.0));
  m.x += gp_test::noise_matrix(n, 3, 0.05, 8);
  return m;
}

gkc::gp::Neighbourhoods ring_neighbourhoods(Eigen::Index n, Eigen::Index half) {
  gkc::gp::Neighbourhoods h(2 * half, n);
  for (Eigen::Index l = 0; l < n; ++l)
    for (Eigen::Index k = 0; k < half; ++k) {
      h(2 * k, l) = (l + k + 1) % n;
      h(2 * k + 1, l) = (l + n - k - 1) % n;
    }
  return h;
}

}  // namespace

TEST_CASE("local learning with the full neighbourhood takes the full-batch gradient step", "[gp][local]") {
  auto m = ring_model(20);
  auto full = m;
  // every patch is the whole set
  gkc::gp::Neighbourhoods all(19, 20);
  for (Eigen::Index l = 0; l < 20; ++l)
    for (Eigen::Index a = 0, k = 0; k < 20; ++k)
      if (k != l) all(a++, l) = k;
  gkc::gp::LocalLearningOptions o;
  o.iterations = 1;
  o.latent_step = 1e-3;
  o.hyper_step = 1e-4;
  o.max_change = 1e9;  // no clipping
  gkc::gp::learn_local(m, all, o);
  gkc::gp::ModelWorkspace<double> ws;
  gkc::gp::ModelGradient<double> g;
  gkc::gp::model_objective(full, ws, &g);
  const Eigen::MatrixXd expected_x = full.x - 1e-3 * g.x;
  CHECK((m.x - expected_x).cwiseAbs().maxCoeff() < 1e-13);
  const Eigen::VectorXd ty = gkc::gp::parameters(full.kernel_y) - 1e-4 * g.theta_y;
  const Eigen::VectorXd tx = gkc::gp::parameters(full.kernel_x) - 1e-4 * g.theta_x;
  CHECK((gkc::gp::parameters(m.kernel_y) - ty).cwiseAbs().maxCoeff() < 1e-13);
  CHECK((gkc::gp::parameters(m.kernel_x) - tx).cwiseAbs().maxCoeff() < 1e-13);
}

TEST_CASE("local learning is deterministic for a seed and lowers the full objective", "[gp][local]") {
  const auto start = ring_model();
  const auto hoods = ring_neighbourhoods(40, 5);
  gkc::gp::LocalLearningOptions o;
  o.iterations = 400;
  o.latent_step = 2e-3;
  o.hyper_step = 2e-4;
  auto a = start, b = start, c = start;
  const auto ra = gkc::gp::learn_local(a, hoods, o);
  gkc::gp::learn_local(b, hoods, o);
  o.seed = 2;
  gkc::gp::learn_local(c, hoods, o);
  CHECK(ra.steps == 400);
  CHECK(ra.skipped == 0);
  CHECK(a.x == b.x);
  CHECK(gkc::gp::parameters(a.kernel_y) == gkc::gp::parameters(b.kernel_y));
  CHECK(a.x != c.x);
  gkc::gp::ModelWorkspace<double> ws;
  auto* none = static_cast<gkc::gp::ModelGradient<double>*>(nullptr);
  const double before = gkc::gp::model_objective(start, ws, none), after = gkc::gp::model_objective(a, ws, none);
  INFO("full objective before " << before << " after " << after);
  CHECK(after < before);
}

TEST_CASE("multi-threaded local learning on non-overlapping patches is deterministic and lowers the objective",
          "[gp][local]") {
  const auto start = ring_model();
  const auto hoods = ring_neighbourhoods(40, 3);
  gkc::gp::LocalLearningOptions o;
  o.iterations = 300;
  o.latent_step = 2e-3;
  o.hyper_step = 2e-4;
  o.threads = 2;
  auto a = start, b = start;
  const auto ra = gkc::gp::learn_local(a, hoods, o);
  gkc::gp::learn_local(b, hoods, o);
  CHECK(ra.steps == 300);
  CHECK(a.x == b.x);
  CHECK(gkc::gp::parameters(a.kernel_x) == gkc::gp::parameters(b.kernel_x));
  gkc::gp::ModelWorkspace<double> ws;
  auto* none = static_cast<gkc::gp::ModelGradient<double>*>(nullptr);
  CHECK(gkc::gp::model_objective(a, ws, none) < gkc::gp::model_objective(start, ws, none));
  o.threads = 0;
  CHECK_THROWS_WITH(gkc::gp::learn_local(a, hoods, o), Catch::Contains("threads"));
}

TEST_CASE("local learning rejects bad neighbourhoods and options", "[gp][local]") {
  auto m = ring_model(20);
  gkc::gp::Neighbourhoods bad = ring_neighbourhoods(20, 2);
  bad(1, 3) = 20;
  CHECK_THROWS_WITH(gkc::gp::learn_local(m, bad), Catch::Contains("neighbourhoods(1, 3) = 20"));
  CHECK_THROWS_WITH(gkc::gp::learn_local(m, ring_neighbourhoods(19, 2)), Catch::Contains("N = 20"));
  gkc::gp::LocalLearningOptions o;
  o.latent_step = -1;
  CHECK_THROWS_AS(gkc::gp::learn_local(m, ring_neighbourhoods(20, 2), o), std::invalid_argument);
  gkc::gp::ModelOptions bo;
  bo.latent_dim = 2;
  bo.back_constraint_inverse_width = 0.5;
  auto bc = gkc::gp::make_model<double>(gp_test::curve_data(20, 3, 0.0, 1), bo);
  CHECK_THROWS_WITH(gkc::gp::learn_local(bc, ring_neighbourhoods(20, 2)), Catch::Contains("BC-GPLVM"));
}
