#include "core/internal/largest_eigenvalue.h"

#include <cmath>

namespace motionq::internal {
namespace {

constexpr int kMaxIterations = 1000;
constexpr double kRelativeTolerance = 1e-12;

}  // namespace

LargestEigenvalueSolver::LargestEigenvalueSolver(int dimension)
    : vector_(dimension), product_(dimension) {
  ResetStart();
}

// A start with a component along every axis and no symmetry between them.
void LargestEigenvalueSolver::ResetStart() {
  for (Eigen::Index i = 0; i < vector_.size(); ++i)
    vector_[i] = 1.0 + 0.01 * static_cast<double>(i);
  vector_.normalize();
}

double LargestEigenvalueSolver::Solve(const Eigen::MatrixXd& matrix) {
  const auto symmetric = matrix.selfadjointView<Eigen::Lower>();
  double previous = -1;
  bool restarted = false;
  for (int iteration = 1; iteration <= kMaxIterations; ++iteration) {
    product_.noalias() = symmetric * vector_;
    const double rayleigh = vector_.dot(product_);
    const double norm = product_.norm();
    if (!(norm > 0) || !std::isfinite(norm)) {
      // The warm start is orthogonal to the range (or the matrix is zero): try a fresh start
      // once before concluding lambda_max is 0.
      if (restarted) {
        last_iterations_ = iteration;
        ResetStart();
        return 0;
      }
      restarted = true;
      ResetStart();
      continue;
    }
    vector_ = product_ / norm;
    if (std::abs(rayleigh - previous) <= kRelativeTolerance * rayleigh) {
      last_iterations_ = iteration;
      return rayleigh;
    }
    previous = rayleigh;
  }
  last_iterations_ = kMaxIterations;
  return previous;
}

}  // namespace motionq::internal
