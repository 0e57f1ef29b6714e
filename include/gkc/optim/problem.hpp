/// @file
/// The problem form every gkc optimiser takes: `Scalar f(const Vector& x, Vector& grad)`.
///
/// An objective is any callable `f(x, grad)` that returns the value at x and overwrites `grad`
/// (same length as x) with the gradient — exactly what LBFGSpp's solvers call. gkc minimises;
/// to maximise a correlation, return its negative (and the negated gradient).
#pragma once

#include <Eigen/Core>
#include <string>

namespace gkc {
namespace optim {

/// How an optimisation ended. Numerical outcomes are reported, never thrown (STYLE.md).
enum class Status {
  converged,           ///< gradient-norm or objective-decrease test met
  max_iterations,      ///< iteration budget used up; x is the best iterate found
  line_search_failed,  ///< the line search could not make progress; x is the best iterate
  non_finite,          ///< the objective returned NaN/Inf; x is the best finite iterate
};

inline const char* to_string(Status s) {
  switch (s) {
    case Status::converged: return "converged";
    case Status::max_iterations: return "max_iterations";
    case Status::line_search_failed: return "line_search_failed";
    case Status::non_finite: return "non_finite";
  }
  return "unknown";
}

/// Result of a minimisation: the best iterate seen (lowest finite value), not merely the last.
template <class Scalar>
struct Result {
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> x;
  Scalar value = Scalar(0);
  Status status = Status::converged;
  int iterations = 0;   ///< solver iterations
  int evaluations = 0;  ///< objective + gradient evaluations
  std::string message;  ///< the solver's own message when it stopped abnormally
  bool ok() const { return status == Status::converged || status == Status::max_iterations; }
};

}  // namespace optim
}  // namespace gkc
