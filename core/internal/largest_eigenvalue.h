// Largest eigenvalue of a small symmetric positive semi-definite matrix by restarted Lanczos,
// warm-started from the previous call's Ritz vector: consecutive sliding windows have nearly
// the same principal direction, so one short Krylov cycle usually suffices (about 3x fewer
// matrix-vector products than power iteration, which converges only as (lambda2/lambda1)^k).
//
// Not thread-safe (holds the warm-start vector); use one solver per thread and matrix size.
#ifndef MOTIONQ_CORE_INTERNAL_LARGEST_EIGENVALUE_H_
#define MOTIONQ_CORE_INTERNAL_LARGEST_EIGENVALUE_H_

#include <Eigen/Core>

namespace motionq::internal {

class LargestEigenvalueSolver {
 public:
  // `dimension` is a multiple of 4 (see Solve).
  explicit LargestEigenvalueSolver(int dimension);

  // `matrix` is d x d and symmetric (both triangles filled: a full product vectorises better
  // than a self-adjoint one at this size), with d a multiple of 4 (pad with zero rows and
  // columns: they leave the largest eigenvalue of a PSD matrix unchanged). Returns lambda_max (>= 0
  // for PSD input) to about 1e-7 relative: the Ritz residual is below 1e-5 lambda and the
  // eigenvalue error is of the order of the squared residual over the spectral gap. Features need
  // no more, and every Krylov step costs a matrix-vector product.
  double Solve(const Eigen::MatrixXd& matrix);

  // Matrix-vector products of the last Solve.
  int last_products() const { return last_products_; }

 private:
  void ResetStart();
  // Solve's body, compiled for AVX2 and for the baseline (target_clones). Called only from
  // Solve in the same file: clang 14 names the dispatcher of a cloned function "NAME.ifunc", so
  // a caller in another file would not link.
  double SolveCloned(const Eigen::MatrixXd& matrix);

  Eigen::VectorXd start_;
  Eigen::VectorXd product_;
  Eigen::MatrixXd basis_;  // d x (steps + 1) Lanczos vectors
  int last_products_ = 0;
};

}  // namespace motionq::internal

#endif  // MOTIONQ_CORE_INTERNAL_LARGEST_EIGENVALUE_H_
