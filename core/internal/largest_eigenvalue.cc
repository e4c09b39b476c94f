#include "core/internal/largest_eigenvalue.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace motionq::internal {
namespace {

constexpr int kSteps = 3;  // Krylov dimension per cycle
constexpr int kMaxCycles = 200;
constexpr double kResidualTolerance = 1e-5;  // relative to the Ritz value

// The Krylov projection, padded to kSteps x kSteps when the space is smaller: fixed-size
// solvers are several times faster than dynamic ones at this size.
using Small = Eigen::Matrix<double, kSteps, kSteps>;

}  // namespace

LargestEigenvalueSolver::LargestEigenvalueSolver(int dimension)
    : start_(dimension), product_(dimension), basis_(dimension, kSteps + 1) {
  ResetStart();
}

// A start with a component along every axis and no symmetry between them.
void LargestEigenvalueSolver::ResetStart() {
  for (Eigen::Index i = 0; i < start_.size(); ++i) {
    start_[i] = 1.0 + 0.01 * static_cast<double>(i);
  }
  start_.normalize();
}

double LargestEigenvalueSolver::Solve(const Eigen::MatrixXd& matrix) {
  const int d = static_cast<int>(matrix.rows());
  const int steps = std::min(kSteps, d);
  Eigen::Matrix<double, kSteps, 1> alpha, beta;
  Eigen::SelfAdjointEigenSolver<Small> small;
  last_products_ = 0;
  double ritz = 0;
  for (int cycle = 0; cycle < kMaxCycles; ++cycle) {
    basis_.col(0) = start_;
    int k = 0;  // Krylov dimension reached
    double residual_norm = 0;
    for (; k < steps; ++k) {
      Eigen::VectorXd& w = product_;
      w.noalias() = matrix * basis_.col(k);
      ++last_products_;
      alpha[k] = basis_.col(k).dot(w);
      // Full re-orthogonalisation: cheap at this size and keeps the small problem exact.
      w.noalias() -= basis_.leftCols(k + 1) * (basis_.leftCols(k + 1).transpose() * w);
      residual_norm = w.norm();
      beta[k] = residual_norm;
      if (!(residual_norm > 1e-14 * std::max(1.0, std::abs(alpha[k])))) {
        ++k;
        residual_norm = 0;  // the Krylov space is invariant: its Ritz values are exact
        break;
      }
      basis_.col(k + 1) = w / residual_norm;
    }
    // Padding eigenvalues sit below every Ritz value of a PSD matrix, so they are never the top.
    double pad = -1;
    for (int i = 0; i < k; ++i) pad = std::min(pad, -1 - std::abs(alpha[i]));
    Small t = Small::Zero();
    for (int i = 0; i < kSteps; ++i) t(i, i) = i < k ? alpha[i] : pad;
    for (int i = 0; i + 1 < k; ++i) t(i + 1, i) = t(i, i + 1) = beta[i];
    small.compute(t);
    const int top = kSteps - 1;  // eigenvalues are sorted ascending
    ritz = small.eigenvalues()[top];
    const auto s = small.eigenvectors().col(top);
    start_ = basis_.leftCols(k) * s.head(k);
    const double norm = start_.norm();
    if (!(norm > 0) || !std::isfinite(ritz)) {
      ResetStart();
      return 0;
    }
    start_ /= norm;
    const double residual = residual_norm * std::abs(s[k - 1]);
    if (residual <= kResidualTolerance * std::abs(ritz) || residual == 0) return ritz;
  }
  return ritz;
}

}  // namespace motionq::internal
