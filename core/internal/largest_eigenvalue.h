// Largest eigenvalue of a small symmetric positive semi-definite matrix by power iteration,
// warm-started from the previous call's eigenvector: consecutive sliding windows have nearly
// the same principal direction, so a few iterations usually suffice.
//
// Not thread-safe (holds the warm-start vector); use one solver per thread and matrix size.
#ifndef MOTIONQ_CORE_INTERNAL_LARGEST_EIGENVALUE_H_
#define MOTIONQ_CORE_INTERNAL_LARGEST_EIGENVALUE_H_

#include <Eigen/Core>

namespace motionq::internal {

class LargestEigenvalueSolver {
 public:
  explicit LargestEigenvalueSolver(int dimension);

  // `matrix` is d x d; only its lower triangle is read. Returns lambda_max (>= 0 for PSD input),
  // accurate to about 1e-9 relative.
  double Solve(const Eigen::MatrixXd& matrix);

  int last_iterations() const { return last_iterations_; }

 private:
  void ResetStart();

  Eigen::VectorXd vector_;
  Eigen::VectorXd product_;
  int last_iterations_ = 0;
};

}  // namespace motionq::internal

#endif  // MOTIONQ_CORE_INTERNAL_LARGEST_EIGENVALUE_H_
