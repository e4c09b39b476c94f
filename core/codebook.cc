#include "core/codebook.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <random>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "core/internal/semantic_cube.h"
#include "core/kmeans.h"
#include "util/status.h"

namespace motionq {
namespace {

constexpr int kDims = 3;
constexpr int kComponents = kSymbolCount;
using Points = Eigen::Matrix<double, Eigen::Dynamic, kDims, Eigen::RowMajor>;
using Means = Codebook::Means;

double Transform(const Normalisation& n, int d, double x) {
  const double y = n.kind == NormalisationKind::kLogZScore ? std::log(x + n.log_epsilon) : x;
  return (y - n.offset[d]) / n.scale[d];
}

Normalisation FitNormalisation(const std::vector<FeatureMatrix>& clips, std::int64_t windows,
                               NormalisationKind kind) {
  Normalisation n;
  n.kind = kind;
  if (kind == NormalisationKind::kLogZScore) {
    // The floor below which motion counts as stillness, relative to the typical magnitude, so
    // the model does not depend on the unit channels are measured in.
    double total = 0;
    for (const FeatureMatrix& clip : clips) total += clip.sum();
    const double mean = total / (static_cast<double>(windows) * kDims);
    n.log_epsilon = mean > 0 ? 0.01 * mean : 1e-6;
  }
  Normalisation identity = n;
  std::array<double, kDims> sum{}, sum_squares{};
  for (const FeatureMatrix& clip : clips) {
    for (Eigen::Index i = 0; i < clip.rows(); ++i) {
      for (int d = 0; d < kDims; ++d) {
        const double y = Transform(identity, d, clip(i, d));
        sum[d] += y;
        sum_squares[d] += y * y;
      }
    }
  }
  for (int d = 0; d < kDims; ++d) {
    const double mean = sum[d] / static_cast<double>(windows);
    const double variance =
        std::max(0.0, sum_squares[d] / static_cast<double>(windows) - mean * mean);
    n.offset[d] = mean;
    n.scale[d] = variance > 0 ? std::sqrt(variance) : 1.0;
  }
  return n;
}

// Mixture parameters during training.
struct Mixture {
  Means means = Means::Zero();
  std::array<double, kComponents> weights{};
  std::array<double, kDims> variance{1, 1, 1};
};

struct EmResult {
  Mixture mixture;
  double log_likelihood = -std::numeric_limits<double>::infinity();
  int iterations = 0;
  bool converged = false;
  std::vector<double> trace;
};

// Per-row log of weight * Gaussian density, for every component.
void LogJoint(const Points& x, const Mixture& m, Eigen::MatrixXd& log_joint) {
  const Eigen::Index n = x.rows();
  log_joint.resize(n, kComponents);
  double log_norm = 0;
  for (int d = 0; d < kDims; ++d) log_norm += std::log(2 * std::numbers::pi * m.variance[d]);
  for (int k = 0; k < kComponents; ++k) {
    const double log_weight =
        m.weights[k] > 0 ? std::log(m.weights[k]) : -std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < n; ++i) {
      double q = 0;
      for (int d = 0; d < kDims; ++d) {
        const double diff = x(i, d) - m.means(k, d);
        q += diff * diff / m.variance[d];
      }
      log_joint(i, k) = log_weight - 0.5 * (q + log_norm);
    }
  }
}

// Turns log_joint rows into responsibilities in place; returns the total log-likelihood.
double ToResponsibilities(Eigen::MatrixXd& log_joint) {
  double total = 0;
  for (Eigen::Index i = 0; i < log_joint.rows(); ++i) {
    const double top = log_joint.row(i).maxCoeff();
    double s = 0;
    for (int k = 0; k < kComponents; ++k) {
      log_joint(i, k) = std::exp(log_joint(i, k) - top);
      s += log_joint(i, k);
    }
    log_joint.row(i) /= s;
    total += top + std::log(s);
  }
  return total;
}

// The paper's equations 4-7 plus the shared-variance update, iterated to convergence.
EmResult RunEm(const Points& x, Mixture m, const TrainingOptions& options) {
  const double n = static_cast<double>(x.rows());
  EmResult result;
  Eigen::MatrixXd r;
  LogJoint(x, m, r);
  double log_likelihood = ToResponsibilities(r);
  result.trace.push_back(log_likelihood);
  for (int iteration = 1; iteration <= options.em_iterations; ++iteration) {
    // M-step.
    for (int k = 0; k < kComponents; ++k) {
      const double s = r.col(k).sum();
      m.weights[k] = s / n;
      if (s > 1e-12) m.means.row(k) = (r.col(k).transpose() * x) / s;
    }
    std::array<double, kDims> spread{};
    for (int k = 0; k < kComponents; ++k) {
      for (int d = 0; d < kDims; ++d) {
        spread[d] += (r.col(k).array() * (x.col(d).array() - m.means(k, d)).square()).sum();
      }
    }
    if (options.covariance == CovarianceKind::kSharedIsotropic) {
      const double v =
          std::max(options.variance_floor, (spread[0] + spread[1] + spread[2]) / (kDims * n));
      m.variance = {v, v, v};
    } else {
      for (int d = 0; d < kDims; ++d)
        m.variance[d] = std::max(options.variance_floor, spread[d] / n);
    }
    // E-step.
    LogJoint(x, m, r);
    const double next = ToResponsibilities(r);
    result.trace.push_back(next);
    result.iterations = iteration;
    const double gain = (next - log_likelihood) / n;
    log_likelihood = next;
    if (gain < options.em_tolerance) {
      result.converged = true;
      break;
    }
  }
  result.mixture = m;
  result.log_likelihood = log_likelihood;
  return result;
}

// Hard k-means from k-means++ seeds, turned into a starting mixture (equation 3).
Mixture KMeansStart(const Points& x, std::mt19937_64& rng, const TrainingOptions& options) {
  const Eigen::Index n = x.rows();
  const KMeansResult clusters = KMeans(RowMatrixXd(x), kComponents, rng, options.kmeans_iterations);
  Mixture m;
  m.means = clusters.centres;
  double spread = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    m.weights[clusters.labels[i]] += 1.0 / static_cast<double>(n);
    spread += (x.row(i) - m.means.row(clusters.labels[i])).squaredNorm();
  }
  // An empty cluster would start with weight 0 and could never recover: give it a little.
  for (double& w : m.weights) w = std::max(w, 1e-3);
  const double sum = std::accumulate(m.weights.begin(), m.weights.end(), 0.0);
  for (double& w : m.weights) w /= sum;
  const double v = std::max(options.variance_floor, spread / (kDims * static_cast<double>(n)));
  m.variance = {v, v, v};
  return m;
}

// Corner c of the low/high cube around the normalised mean: -1 or +1 per active body part.
Eigen::RowVector3d Corner(int symbol) {
  const auto& active = internal::kSymbolActiveParts[symbol];
  return {active[0] ? 1.0 : -1.0, active[1] ? 1.0 : -1.0, active[2] ? 1.0 : -1.0};
}

Mixture CornerStart(const TrainingOptions& options) {
  Mixture m;
  for (int k = 0; k < kComponents; ++k) {
    m.means.row(k) = Corner(k);
    m.weights[k] = 1.0 / kComponents;
  }
  m.variance = {0.5, 0.5, 0.5};
  return m;
}

// perm[k] = the symbol given to component k, minimising total squared mean-to-corner distance.
std::array<int, kComponents> MatchCorners(const Means& means) {
  double cost[kComponents][kComponents];
  for (int k = 0; k < kComponents; ++k) {
    for (int s = 0; s < kComponents; ++s) cost[k][s] = (means.row(k) - Corner(s)).squaredNorm();
  }
  std::array<int, kComponents> perm, best;
  std::iota(perm.begin(), perm.end(), 0);
  best = perm;
  double best_cost = std::numeric_limits<double>::infinity();
  do {
    double c = 0;
    for (int k = 0; k < kComponents; ++k) c += cost[k][perm[k]];
    if (c < best_cost) {
      best_cost = c;
      best = perm;
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

absl::Status ValidateOptions(const TrainingOptions& o) {
  MOTIONQ_RETURN_IF_ERROR(ValidateFeatureConfig(o.features));
  if (o.restarts < 0 || (o.restarts == 0 && !o.corner_start)) {
    return absl::InvalidArgumentError("training needs at least one start (restarts or corner)");
  }
  if (o.kmeans_iterations < 1 || o.em_iterations < 0) {
    return absl::InvalidArgumentError("iteration counts must be positive");
  }
  if (!(o.em_tolerance >= 0) || !(o.variance_floor > 0) || !std::isfinite(o.variance_floor)) {
    return absl::InvalidArgumentError("EM tolerance must be >= 0 and the variance floor > 0");
  }
  return absl::OkStatus();
}

}  // namespace

std::string_view NormalisationKindName(NormalisationKind kind) {
  return kind == NormalisationKind::kZScore ? "zscore" : "log-zscore";
}

absl::StatusOr<NormalisationKind> ParseNormalisationKind(std::string_view name) {
  if (name == "zscore") return NormalisationKind::kZScore;
  if (name == "log-zscore") return NormalisationKind::kLogZScore;
  return absl::InvalidArgumentError(absl::StrCat("unknown normalisation '", std::string(name),
                                                 "' (expected zscore or log-zscore)"));
}

absl::StatusOr<Codebook> Codebook::Train(const std::vector<FeatureMatrix>& clips,
                                         const TrainingOptions& options) {
  MOTIONQ_RETURN_IF_ERROR(ValidateOptions(options));
  std::int64_t windows = 0;
  for (size_t c = 0; c < clips.size(); ++c) {
    if (!clips[c].allFinite() || (clips[c].array() < 0).any()) {
      return absl::InvalidArgumentError(
          absl::StrCat("training clip ", c, " has a negative or non-finite feature"));
    }
    windows += clips[c].rows();
  }
  if (windows < kComponents) {
    return absl::InvalidArgumentError(
        absl::StrCat("training needs at least ", kComponents, " windows, got ", windows));
  }
  Codebook codebook;
  codebook.features_ = options.features;
  codebook.covariance_ = options.covariance;
  codebook.normalisation_ = FitNormalisation(clips, windows, options.normalisation);
  Points x(windows, kDims);
  Eigen::Index row = 0;
  for (const FeatureMatrix& clip : clips) {
    x.middleRows(row, clip.rows()) = codebook.Normalise(clip);
    row += clip.rows();
  }

  std::mt19937_64 rng(options.seed);
  EmResult best;
  auto consider = [&best](EmResult candidate) {
    if (candidate.log_likelihood > best.log_likelihood) best = std::move(candidate);
  };
  if (options.corner_start) consider(RunEm(x, CornerStart(options), options));
  for (int r = 0; r < options.restarts; ++r)
    consider(RunEm(x, KMeansStart(x, rng, options), options));

  const std::array<int, kComponents> symbol_of = MatchCorners(best.mixture.means);
  for (int k = 0; k < kComponents; ++k) {
    codebook.means_.row(symbol_of[k]) = best.mixture.means.row(k);
    codebook.weights_[symbol_of[k]] = best.mixture.weights[k];
  }
  codebook.variance_ = best.mixture.variance;
  TrainingSummary& summary = codebook.summary_;
  summary.clip_count = static_cast<int>(clips.size());
  summary.window_count = windows;
  summary.seed = options.seed;
  summary.restarts = options.restarts;
  summary.log_likelihood = best.log_likelihood;
  summary.iterations = best.iterations;
  summary.converged = best.converged;
  summary.log_likelihood_trace = std::move(best.trace);
  return codebook;
}

FeatureMatrix Codebook::Normalise(const FeatureMatrix& features) const {
  FeatureMatrix out(features.rows(), 3);
  for (Eigen::Index i = 0; i < features.rows(); ++i) {
    for (int d = 0; d < kDims; ++d) out(i, d) = Transform(normalisation_, d, features(i, d));
  }
  return out;
}

Codebook::Responsibilities Codebook::ResponsibilitiesOf(const FeatureMatrix& features) const {
  Mixture m{means_, weights_, variance_};
  Eigen::MatrixXd r;
  LogJoint(Normalise(features), m, r);
  ToResponsibilities(r);
  return r;
}

double Codebook::LogLikelihood(const FeatureMatrix& features) const {
  Mixture m{means_, weights_, variance_};
  Eigen::MatrixXd r;
  LogJoint(Normalise(features), m, r);
  return ToResponsibilities(r);
}

std::vector<Symbol> Codebook::Quantize(const FeatureMatrix& features) const {
  std::array<double, kComponents> log_weight;
  for (int k = 0; k < kComponents; ++k) {
    log_weight[k] =
        weights_[k] > 0 ? std::log(weights_[k]) : -std::numeric_limits<double>::infinity();
  }
  std::array<double, kDims> inverse_variance;
  for (int d = 0; d < kDims; ++d) inverse_variance[d] = 0.5 / variance_[d];
  std::vector<Symbol> symbols(features.rows());
  for (Eigen::Index i = 0; i < features.rows(); ++i) {
    double z[kDims];
    for (int d = 0; d < kDims; ++d) z[d] = Transform(normalisation_, d, features(i, d));
    int best = 0;
    double best_score = -std::numeric_limits<double>::infinity();
    for (int k = 0; k < kComponents; ++k) {
      double score = log_weight[k];
      for (int d = 0; d < kDims; ++d) {
        const double diff = z[d] - means_(k, d);
        score -= diff * diff * inverse_variance[d];
      }
      if (score > best_score) {
        best_score = score;
        best = k;
      }
    }
    symbols[i] = static_cast<Symbol>(best);
  }
  return symbols;
}

v1::Codebook Codebook::ToProto() const {
  v1::Codebook proto;
  proto.set_format_version(1);
  v1::FeatureConfig* f = proto.mutable_features();
  f->set_window_seconds(features_.window_seconds);
  f->set_stride_seconds(features_.stride_seconds);
  f->set_variant(static_cast<v1::FeatureVariant>(static_cast<int>(features_.variant) + 1));
  f->set_version(static_cast<std::uint32_t>(features_.version));
  v1::Normalisation* n = proto.mutable_normalisation();
  n->set_kind(normalisation_.kind == NormalisationKind::kZScore
                  ? v1::NORMALISATION_KIND_ZSCORE
                  : v1::NORMALISATION_KIND_LOG_ZSCORE);
  for (int d = 0; d < kDims; ++d) {
    n->add_offset(normalisation_.offset[d]);
    n->add_scale(normalisation_.scale[d]);
    proto.add_variance(variance_[d]);
  }
  n->set_log_epsilon(normalisation_.log_epsilon);
  proto.set_covariance(covariance_ == CovarianceKind::kSharedIsotropic
                           ? v1::COVARIANCE_KIND_SHARED_ISOTROPIC
                           : v1::COVARIANCE_KIND_SHARED_DIAGONAL);
  for (int k = 0; k < kComponents; ++k) {
    v1::Component* c = proto.add_components();
    c->set_label(static_cast<v1::Symbol>(k));
    for (int d = 0; d < kDims; ++d) c->add_mean(means_(k, d));
    c->set_weight(weights_[k]);
  }
  v1::TrainingSummary* t = proto.mutable_training();
  t->set_clip_count(static_cast<std::uint32_t>(summary_.clip_count));
  t->set_window_count(static_cast<std::uint64_t>(summary_.window_count));
  t->set_seed(summary_.seed);
  t->set_restarts(static_cast<std::uint32_t>(summary_.restarts));
  t->set_log_likelihood(summary_.log_likelihood);
  t->set_iterations(static_cast<std::uint32_t>(summary_.iterations));
  t->set_converged(summary_.converged);
  return proto;
}

absl::StatusOr<Codebook> Codebook::FromProto(const v1::Codebook& proto) {
  auto invalid = [](auto&&... parts) {
    return absl::InvalidArgumentError(absl::StrCat("invalid codebook: ", parts...));
  };
  if (proto.format_version() != 1) {
    return invalid("format_version ", proto.format_version(), " is not supported (expected 1)");
  }
  Codebook codebook;
  const v1::FeatureConfig& f = proto.features();
  codebook.features_.window_seconds = f.window_seconds();
  codebook.features_.stride_seconds = f.stride_seconds();
  // Written before versions were recorded: channel values.
  if (f.version() > static_cast<std::uint32_t>(kJointRotationFeatures)) {
    return invalid("feature version ", f.version(),
                   " is newer than this build, which knows versions 1 and 2");
  }
  codebook.features_.version =
      f.version() == 0 ? kChannelValueFeatures : static_cast<int>(f.version());
  if (absl::Status s = ValidateFeatureConfig(codebook.features_); !s.ok()) {
    return invalid(s.message());
  }
  if (f.variant() < v1::FEATURE_VARIANT_RAW ||
      f.variant() > v1::FEATURE_VARIANT_CENTERED_VELOCITY_UNWRAPPED) {
    return invalid("unknown feature variant ", static_cast<int>(f.variant()));
  }
  codebook.features_.variant = static_cast<FeatureVariant>(static_cast<int>(f.variant()) - 1);

  const v1::Normalisation& n = proto.normalisation();
  if (n.kind() == v1::NORMALISATION_KIND_ZSCORE) {
    codebook.normalisation_.kind = NormalisationKind::kZScore;
  } else if (n.kind() == v1::NORMALISATION_KIND_LOG_ZSCORE) {
    codebook.normalisation_.kind = NormalisationKind::kLogZScore;
    if (!std::isfinite(n.log_epsilon()) || n.log_epsilon() <= 0) {
      return invalid("log_epsilon must be finite and positive, got ", n.log_epsilon());
    }
  } else {
    return invalid("unknown normalisation kind ", static_cast<int>(n.kind()));
  }
  codebook.normalisation_.log_epsilon = n.log_epsilon();
  if (n.offset_size() != kDims || n.scale_size() != kDims) {
    return invalid("normalisation needs 3 offsets and 3 scales, got ", n.offset_size(), " and ",
                   n.scale_size());
  }
  if (proto.variance_size() != kDims) {
    return invalid("expected 3 variances, got ", proto.variance_size());
  }
  for (int d = 0; d < kDims; ++d) {
    if (!std::isfinite(n.offset(d))) return invalid("normalisation offset ", d, " is not finite");
    if (!std::isfinite(n.scale(d)) || n.scale(d) <= 0) {
      return invalid("normalisation scale ", d, " must be finite and positive");
    }
    if (!std::isfinite(proto.variance(d)) || proto.variance(d) <= 0) {
      return invalid("variance ", d, " must be finite and positive, got ", proto.variance(d));
    }
    codebook.normalisation_.offset[d] = n.offset(d);
    codebook.normalisation_.scale[d] = n.scale(d);
    codebook.variance_[d] = proto.variance(d);
  }
  if (proto.covariance() == v1::COVARIANCE_KIND_SHARED_ISOTROPIC) {
    codebook.covariance_ = CovarianceKind::kSharedIsotropic;
  } else if (proto.covariance() == v1::COVARIANCE_KIND_SHARED_DIAGONAL) {
    codebook.covariance_ = CovarianceKind::kSharedDiagonal;
  } else {
    return invalid("unknown covariance kind ", static_cast<int>(proto.covariance()));
  }

  if (proto.components_size() != kComponents) {
    return invalid("expected 8 components, got ", proto.components_size());
  }
  std::array<bool, kComponents> seen{};
  double weight_sum = 0;
  for (int k = 0; k < kComponents; ++k) {
    const v1::Component& c = proto.components(k);
    const int label = static_cast<int>(c.label());
    if (label < 0 || label >= kComponents) return invalid("component ", k, " has label ", label);
    if (seen[label]) {
      return invalid("label ", std::string(SymbolName(static_cast<Symbol>(label))),
                     " is used twice");
    }
    seen[label] = true;
    if (c.mean_size() != kDims) {
      return invalid("component ", k, " has ", c.mean_size(), " mean values, expected 3");
    }
    for (int d = 0; d < kDims; ++d) {
      if (!std::isfinite(c.mean(d))) return invalid("component ", k, " mean is not finite");
      codebook.means_(label, d) = c.mean(d);
    }
    if (!std::isfinite(c.weight()) || c.weight() < 0) {
      return invalid("component ", k, " weight must be finite and non-negative");
    }
    codebook.weights_[label] = c.weight();
    weight_sum += c.weight();
  }
  if (std::abs(weight_sum - 1) > 1e-6) {
    return invalid("component weights sum to ", weight_sum, ", expected 1");
  }
  const v1::TrainingSummary& t = proto.training();
  codebook.summary_.clip_count = static_cast<int>(t.clip_count());
  codebook.summary_.window_count = static_cast<std::int64_t>(t.window_count());
  codebook.summary_.seed = t.seed();
  codebook.summary_.restarts = static_cast<int>(t.restarts());
  codebook.summary_.log_likelihood = t.log_likelihood();
  codebook.summary_.iterations = static_cast<int>(t.iterations());
  codebook.summary_.converged = t.converged();
  return codebook;
}

}  // namespace motionq
