#include "core/kmeans.h"

#include <limits>

namespace motionq {

int NearestCentre(const RowMatrixXd& centres, const Eigen::Ref<const Eigen::RowVectorXd>& point) {
  int best = 0;
  double best_distance = std::numeric_limits<double>::infinity();
  for (Eigen::Index k = 0; k < centres.rows(); ++k) {
    const double distance = (centres.row(k) - point).squaredNorm();
    if (distance < best_distance) {
      best_distance = distance;
      best = static_cast<int>(k);
    }
  }
  return best;
}

KMeansResult KMeans(const RowMatrixXd& points, int k, std::mt19937_64& rng, int max_iterations) {
  const Eigen::Index n = points.rows();
  KMeansResult result;
  RowMatrixXd& centres = result.centres;
  centres.resize(k, points.cols());
  std::vector<double> nearest(n, std::numeric_limits<double>::infinity());
  std::uniform_int_distribution<Eigen::Index> pick(0, n - 1);
  centres.row(0) = points.row(pick(rng));
  for (int c = 1; c < k; ++c) {
    double total = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      nearest[i] = std::min(nearest[i], (points.row(i) - centres.row(c - 1)).squaredNorm());
      total += nearest[i];
    }
    Eigen::Index chosen = pick(rng);
    if (total > 0) {
      // D^2 sampling: a point is picked with probability proportional to its squared distance.
      double target = std::uniform_real_distribution<double>(0, total)(rng);
      for (Eigen::Index i = 0; i < n; ++i) {
        target -= nearest[i];
        if (target <= 0 && nearest[i] > 0) {
          chosen = i;
          break;
        }
      }
    }
    centres.row(c) = points.row(chosen);
  }
  result.labels.assign(n, -1);
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      const int label = NearestCentre(centres, points.row(i));
      changed |= result.labels[i] != label;
      result.labels[i] = label;
    }
    if (!changed) break;
    RowMatrixXd sums = RowMatrixXd::Zero(k, points.cols());
    std::vector<double> counts(k, 0);
    for (Eigen::Index i = 0; i < n; ++i) {
      sums.row(result.labels[i]) += points.row(i);
      counts[result.labels[i]] += 1;
    }
    // An empty cluster keeps its centre.
    for (int c = 0; c < k; ++c) {
      if (counts[c] > 0) centres.row(c) = sums.row(c) / counts[c];
    }
  }
  return result;
}

}  // namespace motionq
