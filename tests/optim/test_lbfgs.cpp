#include <catch2/catch.hpp>
#include <gkc/optim.hpp>

namespace {

// Rosenbrock in n dimensions: minimum 0 at (1, …, 1).
template <class Scalar>
struct Rosenbrock {
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  Scalar operator()(const Vector& x, Vector& g) const {
    Scalar f = 0;
    g.setZero(x.size());
    for (Eigen::Index i = 0; i + 1 < x.size(); ++i) {
      const Scalar a = x[i + 1] - x[i] * x[i], b = Scalar(1) - x[i];
      f += Scalar(100) * a * a + b * b;
      g[i] += Scalar(-400) * a * x[i] - Scalar(2) * b;
      g[i + 1] += Scalar(200) * a;
    }
    return f;
  }
};

}  // namespace

TEST_CASE("minimize_lbfgs converges on Rosenbrock with every line search", "[optim]") {
  using gkc::optim::LineSearch;
  for (LineSearch ls : {LineSearch::nocedal_wright, LineSearch::backtracking_wolfe,
                        LineSearch::backtracking_strong_wolfe}) {
    gkc::optim::LbfgsOptions opt;
    opt.line_search = ls;
    opt.max_iterations = 500;
    opt.epsilon = 1e-8;
    opt.epsilon_rel = 0;
    opt.past = 0;
    Eigen::VectorXd x0 = Eigen::VectorXd::Constant(10, -1.2);
    const auto r = gkc::optim::minimize_lbfgs(Rosenbrock<double>{}, x0, opt);
    INFO("line search " << int(ls) << " status " << gkc::optim::to_string(r.status) << " " << r.message);
    CHECK(r.status == gkc::optim::Status::converged);
    CHECK((r.x.array() - 1).abs().maxCoeff() < 1e-5);
    CHECK(r.value < 1e-10);
    CHECK(r.evaluations >= r.iterations);
  }
}

TEST_CASE("minimize_lbfgs reports an exhausted budget with the best iterate", "[optim]") {
  gkc::optim::LbfgsOptions opt;
  opt.max_iterations = 3;
  opt.past = 0;
  Eigen::VectorXd x0 = Eigen::VectorXd::Constant(6, -1.2);
  Eigen::VectorXd g(6);
  const double f0 = Rosenbrock<double>{}(x0, g);
  const auto r = gkc::optim::minimize_lbfgs(Rosenbrock<double>{}, x0, opt);
  CHECK(r.status == gkc::optim::Status::max_iterations);
  CHECK(r.iterations == 3);
  CHECK(r.value < f0);
  CHECK(Rosenbrock<double>{}(r.x, g) == Approx(r.value));
}

TEST_CASE("minimize_lbfgs turns a NaN objective into a status, not an exception", "[optim]") {
  // f = x² for x > -0.5, NaN beyond: the first step from x0 = 2 (step 1/|g| · g = 1 ... ) may
  // cross into the NaN region; whatever happens, the adapter must not throw and must return a
  // finite best iterate.
  auto f = [](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    g.resize(1);
    if (x[0] < -0.5) {
      g[0] = std::numeric_limits<double>::quiet_NaN();
      return std::numeric_limits<double>::quiet_NaN();
    }
    g[0] = 2 * (x[0] + 0.4) ;
    return (x[0] + 0.4) * (x[0] + 0.4);
  };
  Eigen::VectorXd x0(1);
  x0 << 3.0;
  gkc::optim::Result<double> r;
  REQUIRE_NOTHROW(r = gkc::optim::minimize_lbfgs(f, x0));
  CHECK(std::isfinite(r.value));
  CHECK(r.x[0] >= -0.5);
  CHECK(r.value <= 3.4 * 3.4);
}

TEST_CASE("minimize_lbfgs reports a line search that cannot descend", "[optim]") {
  // A bounded objective whose gradient points the wrong way: no step satisfies sufficient decrease.
  auto f = [](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    const double e = std::exp(-x.squaredNorm());
    g = -2 * e * x;  // the true gradient is +2 e x
    return 1 - e;
  };
  Eigen::VectorXd x0 = Eigen::VectorXd::Constant(3, 0.5);
  const auto r = gkc::optim::minimize_lbfgs(f, x0);
  INFO(gkc::optim::to_string(r.status) << ": " << r.message);
  CHECK(r.status == gkc::optim::Status::line_search_failed);
  CHECK_FALSE(r.message.empty());
  CHECK(r.value == Approx(1 - std::exp(-0.75)));  // nothing better than the start was found
  CHECK(r.x.isApprox(x0));
}

TEST_CASE("minimize_lbfgs rejects bad options and starting points", "[optim]") {
  Eigen::VectorXd x0 = Eigen::VectorXd::Ones(2);
  gkc::optim::LbfgsOptions bad;
  bad.memory = 0;
  CHECK_THROWS_AS(gkc::optim::minimize_lbfgs(Rosenbrock<double>{}, x0, bad), std::invalid_argument);
  bad = {};
  bad.max_linesearch = 0;
  CHECK_THROWS_AS(gkc::optim::minimize_lbfgs(Rosenbrock<double>{}, x0, bad), std::invalid_argument);
  x0[1] = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(gkc::optim::minimize_lbfgs(Rosenbrock<double>{}, x0), std::invalid_argument);
  CHECK_THROWS_AS(gkc::optim::minimize_lbfgs(Rosenbrock<double>{}, Eigen::VectorXd()), std::invalid_argument);
}

TEST_CASE("minimize_lbfgs works in float", "[optim]") {
  gkc::optim::LbfgsOptions opt;
  opt.max_iterations = 300;
  opt.epsilon = 1e-4;
  Eigen::VectorXf x0 = Eigen::VectorXf::Constant(4, 0.5f);
  const auto r = gkc::optim::minimize_lbfgs(Rosenbrock<float>{}, x0, opt);
  CHECK(r.ok());
  CHECK((r.x.array() - 1).abs().maxCoeff() < 2e-2f);
}

TEST_CASE("check_gradient finds a correct gradient and a 1% error", "[optim]") {
  Eigen::VectorXd x(5);
  x << -1.2, 1.0, 0.3, -0.7, 2.0;
  const auto good = gkc::optim::check_gradient(Rosenbrock<double>{}, x);
  CHECK(good.passed(1e-8));
  auto wrong = [](const Eigen::VectorXd& y, Eigen::VectorXd& g) {
    const double f = Rosenbrock<double>{}(y, g);
    g[2] *= 1.01;
    return f;
  };
  const auto bad = gkc::optim::check_gradient(wrong, x);
  CHECK_FALSE(bad.passed(1e-4));
  CHECK(bad.worst_index == 2);
}
