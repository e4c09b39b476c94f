#include "tools/eval_methods.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>

#include "absl/strings/str_cat.h"
#include "core/kmeans.h"
#include "core/knn.h"
#include "core/quantization.h"
#include "search/clip_index.h"
#include "util/parallel.h"
#include "util/status.h"

namespace motionq::tools {
namespace {

constexpr int kClusters = kSymbolCount;

// nearest[i] = id of the nearest other clip to clips[i] under `options`, -1 when none passes
// the filter.
absl::StatusOr<std::vector<std::int64_t>> NearestOtherClips(
    std::vector<search::IndexedClipInfo> clips, const search::SearchOptions& options, int threads) {
  std::vector<std::int64_t> ids;
  for (const search::IndexedClipInfo& clip : clips) ids.push_back(clip.clip_id);
  search::ClipIndex index;
  index.Reset(1, std::move(clips));
  std::vector<std::int64_t> nearest(ids.size(), -1);
  std::vector<absl::Status> failures(ids.size());
  ParallelFor(ids.size(), threads, [&](size_t i) {
    const auto query = index.Find(ids[i]);
    search::SearchOptions one = options;
    one.k = 1;
    one.exclude = ids[i];
    auto hits = index.Search({query->histogram, query->features, query->symbols}, one);
    if (!hits.ok()) {
      failures[i] = hits.status();
    } else if (!hits->empty()) {
      nearest[i] = hits->front().clip->clip_id;
    }
  });
  for (const absl::Status& failure : failures) MOTIONQ_RETURN_IF_ERROR(failure);
  return nearest;
}

absl::StatusOr<std::vector<int>> NearestByHistogram(const std::vector<Histogram>& histograms,
                                                    const std::vector<int>& truth,
                                                    HistogramMetric metric, int threads) {
  std::vector<search::IndexedClipInfo> clips(histograms.size());
  for (size_t i = 0; i < histograms.size(); ++i) {
    clips[i].clip_id = static_cast<std::int64_t>(i);
    clips[i].histogram = histograms[i];
  }
  search::SearchOptions options;
  options.metric = metric;
  options.rerank = search::Rerank::kNone;
  return NearestCategories(std::move(clips), truth, options, threads);
}

Histogram HistogramOfLabels(const std::vector<int>& labels) {
  Histogram histogram{};
  for (int label : labels) histogram[label] += 1.0 / static_cast<double>(labels.size());
  return histogram;
}

// Per-column z-scoring fitted on the training rows.
struct ZScore {
  Eigen::RowVectorXd mean, scale;
  RowMatrixXd Apply(const RowMatrixXd& x) const {
    return (x.rowwise() - mean).array().rowwise() / scale.array();
  }
};

ZScore FitZScore(const RowMatrixXd& x) {
  ZScore z;
  z.mean = x.colwise().mean();
  z.scale = ((x.rowwise() - z.mean).array().square().colwise().sum() / double(x.rows())).sqrt();
  for (Eigen::Index d = 0; d < z.scale.size(); ++d) {
    if (!(z.scale[d] > 0)) z.scale[d] = 1;
  }
  return z;
}

RowMatrixXd Stack(const std::vector<LoadedClip>& clips) {
  Eigen::Index rows = 0;
  for (const LoadedClip& clip : clips) rows += clip.features.rows();
  RowMatrixXd x(rows, 3);
  rows = 0;
  for (const LoadedClip& clip : clips) {
    x.middleRows(rows, clip.features.rows()) = clip.features;
    rows += clip.features.rows();
  }
  return x;
}

std::vector<int> Assign(const RowMatrixXd& centres, const RowMatrixXd& points) {
  std::vector<int> labels(points.rows());
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    labels[i] = NearestCentre(centres, points.row(i));
  return labels;
}

}  // namespace

absl::StatusOr<std::vector<int>> NearestCategories(std::vector<search::IndexedClipInfo> clips,
                                                   const std::vector<int>& truth,
                                                   const search::SearchOptions& options,
                                                   int threads) {
  MOTIONQ_ASSIGN_OR_RETURN(std::vector<std::int64_t> nearest,
                           NearestOtherClips(std::move(clips), options, threads));
  std::vector<int> predicted(nearest.size(), -1);
  for (size_t i = 0; i < nearest.size(); ++i) {
    if (nearest[i] >= 0) predicted[i] = truth[nearest[i]];
  }
  return predicted;
}

absl::StatusOr<std::vector<search::IndexedClipInfo>> IndexWithCodebook(
    const std::vector<LoadedClip>& eval, const std::vector<LoadedClip>& train,
    const EvalSettings& settings, std::uint64_t seed) {
  std::vector<FeatureMatrix> features;
  for (const LoadedClip& clip : train) features.push_back(clip.features);
  TrainingOptions options = settings.training;
  options.seed = seed;
  MOTIONQ_ASSIGN_OR_RETURN(Codebook codebook, Codebook::Train(features, options));
  std::vector<search::IndexedClipInfo> clips(eval.size());
  for (size_t i = 0; i < eval.size(); ++i) {
    clips[i] = search::IndexUnderCodebook(codebook, eval[i].features);
    clips[i].clip_id = static_cast<std::int64_t>(i);
  }
  return clips;
}

namespace {

absl::StatusOr<std::vector<int>> Sgmmem(const std::vector<LoadedClip>& eval,
                                        const std::vector<int>& truth,
                                        const std::vector<LoadedClip>& train,
                                        const EvalSettings& settings, std::uint64_t seed) {
  MOTIONQ_ASSIGN_OR_RETURN(std::vector<search::IndexedClipInfo> clips,
                           IndexWithCodebook(eval, train, settings, seed));
  return NearestCategories(std::move(clips), truth, settings.search, settings.threads);
}

absl::StatusOr<std::vector<int>> KMeans62(const std::vector<LoadedClip>& eval,
                                          const std::vector<int>& truth,
                                          const std::vector<LoadedClip>& train,
                                          const EvalSettings& settings, std::uint64_t seed) {
  // Every 4th training frame is plenty to place 8 centres and keeps the fit to about a second.
  constexpr int kFrameStep = 4;
  const int channels = train.front().motion.channel_count;
  Eigen::Index rows = 0;
  for (const LoadedClip& clip : train) {
    if (clip.motion.channel_count != channels) {
      return absl::InvalidArgumentError("kmeans62 needs one channel layout for all clips");
    }
    rows += (clip.motion.frame_count() + kFrameStep - 1) / kFrameStep;
  }
  RowMatrixXd x(rows, channels);
  rows = 0;
  for (const LoadedClip& clip : train) {
    const auto frames = clip.motion.frames();
    for (Eigen::Index f = 0; f < frames.rows(); f += kFrameStep) x.row(rows++) = frames.row(f);
  }
  const ZScore z = FitZScore(x);
  std::mt19937_64 rng(seed);
  const KMeansResult clusters = KMeans(z.Apply(x), kClusters, rng, 50);
  std::vector<Histogram> histograms(eval.size());
  for (size_t i = 0; i < eval.size(); ++i) {
    if (eval[i].motion.channel_count != channels) {
      return absl::InvalidArgumentError("kmeans62 needs one channel layout for all clips");
    }
    histograms[i] = HistogramOfLabels(Assign(clusters.centres, z.Apply(eval[i].motion.frames())));
  }
  return NearestByHistogram(histograms, truth, settings.search.metric, settings.threads);
}

absl::StatusOr<std::vector<int>> KMeans3(const std::vector<LoadedClip>& eval,
                                         const std::vector<int>& truth,
                                         const std::vector<LoadedClip>& train,
                                         const EvalSettings& settings, std::uint64_t seed) {
  const RowMatrixXd x = Stack(train);
  const ZScore z = FitZScore(x);
  std::mt19937_64 rng(seed);
  const KMeansResult clusters = KMeans(z.Apply(x), kClusters, rng, 100);
  std::vector<Histogram> histograms(eval.size());
  for (size_t i = 0; i < eval.size(); ++i) {
    histograms[i] =
        HistogramOfLabels(Assign(clusters.centres, z.Apply(RowMatrixXd(eval[i].features))));
  }
  return NearestByHistogram(histograms, truth, settings.search.metric, settings.threads);
}

// LVQ2.1 (Kohonen et al.): 8 prototypes started by k-means, each labelled with the majority
// category of its windows. When a window falls near the border between its two nearest
// prototypes and exactly one of them has the window's category, that one moves toward the
// window and the other away (LVQ1's unconditional pushes drive prototypes away for good when
// there are more categories than prototypes). Windows are then quantized to their nearest
// prototype.
absl::StatusOr<std::vector<int>> Lvq(const std::vector<LoadedClip>& eval,
                                     const std::vector<int>& truth,
                                     const std::vector<LoadedClip>& train,
                                     const std::vector<int>& train_truth,
                                     const EvalSettings& settings, std::uint64_t seed) {
  constexpr int kEpochs = 10;
  constexpr double kInitialRate = 0.05;
  std::vector<int> window_label;
  for (size_t c = 0; c < train.size(); ++c) {
    if (train_truth[c] < 0) {
      return absl::InvalidArgumentError(
          absl::StrCat("lvq needs a category for training clip ", train[c].listing.clip));
    }
    window_label.insert(window_label.end(), train[c].features.rows(), train_truth[c]);
  }
  const RowMatrixXd raw = Stack(train);
  const ZScore z = FitZScore(raw);
  const RowMatrixXd x = z.Apply(raw);
  std::mt19937_64 rng(seed);
  KMeansResult clusters = KMeans(x, kClusters, rng, 100);
  RowMatrixXd& prototypes = clusters.centres;
  std::vector<int> prototype_label(kClusters, 0);
  for (int k = 0; k < kClusters; ++k) {
    std::map<int, int> votes;
    for (size_t i = 0; i < window_label.size(); ++i) {
      if (clusters.labels[i] == k) ++votes[window_label[i]];
    }
    int best = -1;
    for (const auto& [label, count] : votes) {
      if (best < 0 || count > votes[best]) best = label;
    }
    prototype_label[k] = std::max(best, 0);
  }
  constexpr double kWindow = 0.3;  // relative width of the border zone
  const double border = (1 - kWindow) / (1 + kWindow);
  std::vector<size_t> order(x.rows());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  const double steps = static_cast<double>(kEpochs) * static_cast<double>(order.size());
  double step = 0;
  for (int epoch = 0; epoch < kEpochs; ++epoch) {
    std::shuffle(order.begin(), order.end(), rng);
    for (size_t i : order) {
      const double rate = kInitialRate * (1.0 - step++ / steps);
      int first = -1, second = -1;
      double d_first = std::numeric_limits<double>::infinity(), d_second = d_first;
      for (int k = 0; k < kClusters; ++k) {
        const double d = (prototypes.row(k) - x.row(i)).norm();
        if (d < d_first) {
          second = first;
          d_second = d_first;
          first = k;
          d_first = d;
        } else if (d < d_second) {
          second = k;
          d_second = d;
        }
      }
      const bool first_right = prototype_label[first] == window_label[i];
      const bool second_right = prototype_label[second] == window_label[i];
      if (first_right == second_right || !(d_second > 0) || d_first / d_second <= border) {
        continue;
      }
      const int right = first_right ? first : second;
      const int wrong = first_right ? second : first;
      prototypes.row(right) += rate * (x.row(i) - prototypes.row(right));
      prototypes.row(wrong) -= rate * (x.row(i) - prototypes.row(wrong));
    }
  }
  std::vector<Histogram> histograms(eval.size());
  for (size_t i = 0; i < eval.size(); ++i) {
    histograms[i] = HistogramOfLabels(Assign(prototypes, z.Apply(RowMatrixXd(eval[i].features))));
  }
  return NearestByHistogram(histograms, truth, settings.search.metric, settings.threads);
}

}  // namespace

absl::StatusOr<Method> ParseMethod(std::string_view name) {
  for (Method method : {Method::kSgmmem, Method::kKMeans62, Method::kKMeans3, Method::kLvq}) {
    if (name == MethodName(method)) return method;
  }
  return absl::InvalidArgumentError(absl::StrCat("unknown method '", std::string(name),
                                                 "' (expected sgmmem, kmeans62, kmeans3 or lvq)"));
}

std::string_view MethodName(Method method) {
  switch (method) {
    case Method::kSgmmem:
      return "sgmmem";
    case Method::kKMeans62:
      return "kmeans62";
    case Method::kKMeans3:
      return "kmeans3";
    case Method::kLvq:
      return "lvq";
  }
  return "unknown";
}

absl::StatusOr<std::vector<int>> LeaveOneOutPredictions(const std::vector<LoadedClip>& eval,
                                                        const std::vector<int>& truth,
                                                        const std::vector<LoadedClip>& train,
                                                        const std::vector<int>& train_truth,
                                                        const EvalSettings& settings,
                                                        std::uint64_t seed) {
  if (eval.size() < 2 || train.empty()) {
    return absl::InvalidArgumentError("leave-one-out needs at least 2 clips and a training set");
  }
  switch (settings.method) {
    case Method::kSgmmem:
      return Sgmmem(eval, truth, train, settings, seed);
    case Method::kKMeans62:
      return KMeans62(eval, truth, train, settings, seed);
    case Method::kKMeans3:
      return KMeans3(eval, truth, train, settings, seed);
    case Method::kLvq:
      return Lvq(eval, truth, train, train_truth, settings, seed);
  }
  return absl::InvalidArgumentError("unknown method");
}

}  // namespace motionq::tools
