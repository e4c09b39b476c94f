// k-means clustering: k-means++ seeding from a caller-owned random engine, then Lloyd
// iterations. Deterministic for a given engine state. Used to start the codebook's EM and by
// the evaluation's k-means and LVQ baselines. Pure functions, thread-safe.
#ifndef MOTIONQ_CORE_KMEANS_H_
#define MOTIONQ_CORE_KMEANS_H_

#include <Eigen/Core>
#include <random>
#include <vector>

#include "core/motion.h"

namespace motionq {

struct KMeansResult {
  RowMatrixXd centres;      // k x dims
  std::vector<int> labels;  // nearest centre of each point
};

// Precondition: points.rows() >= 1, k >= 1, max_iterations >= 1. When there are fewer
// distinct points than k, some centres repeat.
KMeansResult KMeans(const RowMatrixXd& points, int k, std::mt19937_64& rng, int max_iterations);

// Index of the nearest centre (squared Euclidean; ties to the lower index).
int NearestCentre(const RowMatrixXd& centres, const Eigen::Ref<const Eigen::RowVectorXd>& point);

}  // namespace motionq

#endif  // MOTIONQ_CORE_KMEANS_H_
