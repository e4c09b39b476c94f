// The semantic codebook (the paper's "Gaussian Mixture Semantic Space", section 4): feature
// normalisation plus an 8-component Gaussian mixture with a shared variance, each component
// labelled with one of the 8 semantic symbols.
//
// Training: normalise the window features of all training clips, seed k-means (8 centres) with
// k-means++ from an explicit seed, refine with EM (the paper's equations 4-7: responsibilities,
// means, mixing weights, plus the shared variance with a floor), stop when the mean per-window
// log-likelihood gain falls below a threshold or at an iteration cap. Several k-means++ restarts
// and one start at the low/high cube corners are run; the highest log-likelihood wins (ties go
// to the earlier start), so a seed fully determines the model. Labels: the component means are
// matched one-to-one to the 8 corners of the low/high cube of (torso, arms, legs) by the
// assignment of least total squared distance (exhaustive over the 8! permutations).
//
// A Codebook is immutable after construction and safe to use from several threads.
#ifndef MOTIONQ_CORE_CODEBOOK_H_
#define MOTIONQ_CORE_CODEBOOK_H_

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "core/symbol.h"
#include "core/window_features.h"
#include "motionq/v1/codebook.pb.h"

namespace motionq {

enum class NormalisationKind : std::uint8_t {
  kZScore,     // z = (x - mean) / std per dimension
  kLogZScore,  // z = (log(x + epsilon) - mean) / std: singular values are heavy-tailed
};

enum class CovarianceKind : std::uint8_t {
  kSharedIsotropic,  // the paper's single epsilon
  kSharedDiagonal,   // one variance per dimension, shared by all components
};

std::string_view NormalisationKindName(NormalisationKind kind);  // "zscore", "log-zscore"
absl::StatusOr<NormalisationKind> ParseNormalisationKind(std::string_view name);

struct Normalisation {
  NormalisationKind kind = NormalisationKind::kLogZScore;
  std::array<double, 3> offset{0, 0, 0};
  std::array<double, 3> scale{1, 1, 1};
  double log_epsilon = 1e-3;
};

struct TrainingOptions {
  FeatureConfig features;  // recorded in the model; the clips must have been extracted with it
  NormalisationKind normalisation = NormalisationKind::kLogZScore;
  CovarianceKind covariance = CovarianceKind::kSharedIsotropic;
  std::uint64_t seed = 1;
  int restarts = 8;          // k-means++ starts (>= 0)
  bool corner_start = true;  // also start EM from the cube corners
  int kmeans_iterations = 50;
  int em_iterations = 1000;
  double em_tolerance = 1e-6;    // stop when the mean log-likelihood per window gains less
  double variance_floor = 1e-3;  // in normalised units
};

struct TrainingSummary {
  int clip_count = 0;
  std::int64_t window_count = 0;
  std::uint64_t seed = 0;
  int restarts = 0;
  double log_likelihood = 0;  // total over the training windows
  int iterations = 0;         // EM iterations of the kept start
  bool converged = false;
  // Total log-likelihood after each EM iteration of the kept start (not stored in the proto).
  std::vector<double> log_likelihood_trace;
};

class Codebook {
 public:
  using Means = Eigen::Matrix<double, kSymbolCount, 3, Eigen::RowMajor>;
  using Responsibilities = Eigen::Matrix<double, Eigen::Dynamic, kSymbolCount, Eigen::RowMajor>;

  // InvalidArgument when there are fewer than 8 windows in total, a value is not finite or
  // negative, or an option is out of range.
  static absl::StatusOr<Codebook> Train(const std::vector<FeatureMatrix>& clips,
                                        const TrainingOptions& options);

  // Validates everything (see codebook_file.h) and fails with InvalidArgument saying what is
  // wrong.
  static absl::StatusOr<Codebook> FromProto(const v1::Codebook& proto);
  v1::Codebook ToProto() const;

  // Feature rows mapped into the normalised space the mixture lives in.
  FeatureMatrix Normalise(const FeatureMatrix& features) const;
  // Posterior P(symbol | window) per row (equation 10), columns indexed by Symbol.
  Responsibilities ResponsibilitiesOf(const FeatureMatrix& features) const;
  // argmax of the responsibilities per window (equation 11); ties go to the lower Symbol.
  std::vector<Symbol> Quantize(const FeatureMatrix& features) const;
  // Total log-likelihood of the windows under the mixture.
  double LogLikelihood(const FeatureMatrix& features) const;

  const FeatureConfig& features() const { return features_; }
  const Normalisation& normalisation() const { return normalisation_; }
  CovarianceKind covariance() const { return covariance_; }
  const Means& means() const { return means_; }  // row = Symbol, normalised space
  const std::array<double, kSymbolCount>& weights() const { return weights_; }
  const std::array<double, 3>& variance() const { return variance_; }
  const TrainingSummary& summary() const { return summary_; }

 private:
  Codebook() = default;

  FeatureConfig features_;
  Normalisation normalisation_;
  CovarianceKind covariance_ = CovarianceKind::kSharedIsotropic;
  Means means_ = Means::Zero();
  std::array<double, kSymbolCount> weights_{};
  std::array<double, 3> variance_{1, 1, 1};
  TrainingSummary summary_;
};

}  // namespace motionq

#endif  // MOTIONQ_CORE_CODEBOOK_H_
