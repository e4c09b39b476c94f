#include "core/internal/largest_eigenvalue.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstddef>

#include "core/internal/double4.h"

namespace motionq::internal {
namespace {

constexpr int kSteps = 3;  // Krylov dimension per cycle
constexpr int kMaxCycles = 200;
constexpr double kResidualTolerance = 1e-5;  // relative to the Ritz value

// The Krylov projection, padded to kSteps x kSteps when the space is smaller: fixed-size
// solvers are several times faster than dynamic ones at this size.
using Small = Eigen::Matrix<double, kSteps, kSteps>;

// y = A x for the column-major d x d `a`, d a multiple of 4: the products are most of the
// solver's work, and Eigen's general kernel for baseline x86-64 takes several times the
// instructions of this loop's AVX2 clone at d <= 24.
__attribute__((target_clones("avx2", "default"))) void MatrixTimesVector(const double* __restrict a,
                                                                         int d,
                                                                         const double* __restrict x,
                                                                         double* __restrict y) {
  const int vectors = d / kDouble4Lanes;
  Double4* out = AsDouble4(y);
  for (int v = 0; v < vectors; ++v) out[v] = Double4{};
  // Four columns per pass over y quarter its loads and stores.
  for (int j = 0; j < d; j += 4) {
    const Double4* c0 = AsDouble4(a + static_cast<std::ptrdiff_t>(j) * d);
    const Double4* c1 = c0 + vectors;
    const Double4* c2 = c1 + vectors;
    const Double4* c3 = c2 + vectors;
    for (int v = 0; v < vectors; ++v) {
      out[v] += (c0[v] * x[j] + c1[v] * x[j + 1]) + (c2[v] * x[j + 2] + c3[v] * x[j + 3]);
    }
  }
}

// Vector kernels on d doubles, d a multiple of 4: at d <= 24, Eigen's dynamic-size expressions
// (a matrix-vector product per re-orthogonalisation) cost more in setup than in arithmetic.
double Dot(const double* a, const double* b, int d) {
  Double4 sum{};
  for (int i = 0; i < d; i += kDouble4Lanes) sum += *AsDouble4(a + i) * *AsDouble4(b + i);
  return (sum[0] + sum[1]) + (sum[2] + sum[3]);
}

// y += factor * x
void AddScaled(double factor, const double* x, double* y, int d) {
  for (int i = 0; i < d; i += kDouble4Lanes) *AsDouble4(y + i) += *AsDouble4(x + i) * factor;
}

// y = factor * x
void Scale(double factor, const double* x, double* y, int d) {
  for (int i = 0; i < d; i += kDouble4Lanes) *AsDouble4(y + i) = *AsDouble4(x + i) * factor;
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

// Cloned too, so that the vector kernels above inline as AVX2 code.
__attribute__((target_clones("avx2", "default"))) double LargestEigenvalueSolver::SolveCloned(
    const Eigen::MatrixXd& matrix) {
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
      double* w = product_.data();
      MatrixTimesVector(matrix.data(), d, basis_.col(k).data(), w);
      ++last_products_;
      // Full (classical) re-orthogonalisation: cheap at this size and keeps the small problem
      // exact. The overlap with the newest vector is the Rayleigh quotient alpha.
      double overlaps[kSteps];
      for (int i = 0; i <= k; ++i) overlaps[i] = Dot(basis_.col(i).data(), w, d);
      for (int i = 0; i <= k; ++i) AddScaled(-overlaps[i], basis_.col(i).data(), w, d);
      alpha[k] = overlaps[k];
      residual_norm = std::sqrt(Dot(w, w, d));
      beta[k] = residual_norm;
      if (!(residual_norm > 1e-14 * std::max(1.0, std::abs(alpha[k])))) {
        ++k;
        residual_norm = 0;  // the Krylov space is invariant: its Ritz values are exact
        break;
      }
      Scale(1 / residual_norm, w, basis_.col(k + 1).data(), d);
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
    start_.setZero();
    for (int i = 0; i < k; ++i) AddScaled(s[i], basis_.col(i).data(), start_.data(), d);
    const double norm = std::sqrt(Dot(start_.data(), start_.data(), d));
    if (!(norm > 0) || !std::isfinite(ritz)) {
      ResetStart();
      return 0;
    }
    Scale(1 / norm, start_.data(), start_.data(), d);
    const double residual = residual_norm * std::abs(s[k - 1]);
    if (residual <= kResidualTolerance * std::abs(ritz) || residual == 0) return ritz;
  }
  return ritz;
}

double LargestEigenvalueSolver::Solve(const Eigen::MatrixXd& matrix) { return SolveCloned(matrix); }

}  // namespace motionq::internal
