#include "core/internal/largest_eigenvalue.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstddef>

namespace motionq::internal {
namespace {

constexpr int kSteps = 3;  // Krylov dimension per cycle
constexpr int kMaxCycles = 200;
constexpr double kResidualTolerance = 1e-5;  // relative to the Ritz value

// The Krylov projection, padded to kSteps x kSteps when the space is smaller: fixed-size
// solvers are several times faster than dynamic ones at this size.
using Small = Eigen::Matrix<double, kSteps, kSteps>;

// y = A x for the column-major d x d `a`: the products are most of the solver's work, and
// Eigen's general kernel for baseline x86-64 takes about twice the instructions of this loop's
// AVX2 clone at d <= 24.
__attribute__((target_clones("avx2", "default"))) void MatrixTimesVector(const double* __restrict a,
                                                                         int d,
                                                                         const double* __restrict x,
                                                                         double* __restrict y) {
  for (int i = 0; i < d; ++i) y[i] = 0;
  // Four columns per pass over y quarter its loads and stores.
  int j = 0;
  for (; j + 4 <= d; j += 4) {
    const double* c0 = a + static_cast<std::ptrdiff_t>(j) * d;
    const double* c1 = c0 + d;
    const double* c2 = c1 + d;
    const double* c3 = c2 + d;
    for (int i = 0; i < d; ++i) {
      y[i] += (c0[i] * x[j] + c1[i] * x[j + 1]) + (c2[i] * x[j + 2] + c3[i] * x[j + 3]);
    }
  }
  for (; j < d; ++j) {
    const double* column = a + static_cast<std::ptrdiff_t>(j) * d;
    for (int i = 0; i < d; ++i) y[i] += column[i] * x[j];
  }
}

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
      MatrixTimesVector(matrix.data(), d, basis_.col(k).data(), w.data());
      ++last_products_;
      alpha[k] = basis_.col(k).dot(w);
      // Full re-orthogonalisation: cheap at this size and keeps the small problem exact.
      // Fixed capacity: a dynamic temporary here was a heap allocation per product.
      const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kSteps, 1> overlaps =
          basis_.leftCols(k + 1).transpose() * w;
      w.noalias() -= basis_.leftCols(k + 1) * overlaps;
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
    // The closed form is accurate enough (the Ritz value needs ~1e-7, the vector is only the
    // next start) and much cheaper than the iterative solver, which cost as much as all the
    // matrix-vector products. A padded, invariant space (rare) keeps the iterative solver:
    // its Ritz values are exact, e.g. 0 for a zero matrix.
    if (k == kSteps) {
      small.computeDirect(t);
    } else {
      small.compute(t);
    }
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
