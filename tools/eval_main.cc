// motionq-eval: fits a codebook (or a baseline quantizer) on labelled CMU clips, classifies
// each clip by its nearest other clip (leave-one-out 1-NN) and prints per-category precision
// and recall, their averages and overall accuracy (the paper's Table 1 layout).
//
//   motionq-eval --labels dev.tsv --data cmu/ [--json out.json] [--seeds 1,2,3,4,5] ...
//
// Defaults are the best configuration measured on dev.tsv; see --help for every option.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "core/status.h"
#include "tools/classification_report.h"
#include "tools/clip_list.h"
#include "tools/clip_set.h"
#include "tools/eval_methods.h"

ABSL_FLAG(std::string, labels, "", "labels TSV: clip<TAB>category<TAB>skeleton");
ABSL_FLAG(std::string, data, "", "folder holding the clips and skeletons");
ABSL_FLAG(std::string, json, "", "write the figures as one JSON object to this file");
ABSL_FLAG(std::string, train, "", "fit on this clip list instead of the labelled clips");
ABSL_FLAG(std::string, method, "sgmmem", "sgmmem, kmeans62, kmeans3 or lvq");
ABSL_FLAG(double, window, 0.5, "window length W in seconds");
ABSL_FLAG(double, stride, 0.125, "window stride S in seconds");
ABSL_FLAG(std::string, variant, "centered-velocity-unwrapped",
          "raw (paper), centered, centered-velocity, centered-velocity-unwrapped");
ABSL_FLAG(std::string, normalisation, "log-zscore", "zscore or log-zscore");
ABSL_FLAG(std::string, covariance, "isotropic", "shared isotropic or diagonal variance");
ABSL_FLAG(std::string, metric, "chi-square", "l1, l2, chi-square or intersection");
ABSL_FLAG(std::string, rerank, "dtw-features", "none, dtw-features or dtw-symbols");
ABSL_FLAG(int, rerank_candidates, 16, "histogram candidates re-ranked by DTW");
ABSL_FLAG(double, band, 0.2, "DTW Sakoe-Chiba band as a fraction of the length (1 = none)");
ABSL_FLAG(std::string, seeds, "1", "comma-separated seeds; several report mean and spread");
ABSL_FLAG(int, restarts, 8, "k-means++ restarts of the codebook fit");
ABSL_FLAG(bool, corner_start, true, "also start EM at the cube corners");
ABSL_FLAG(double, fps, 120.0, "frame rate of the AMC clips");
ABSL_FLAG(int, threads, 2, "worker threads");
ABSL_FLAG(bool, show_errors, false, "list every misclassified clip (per seed)");

namespace motionq::tools {
namespace {

absl::Status Run() {
  const std::string labels_path = absl::GetFlag(FLAGS_labels);
  const std::string data = absl::GetFlag(FLAGS_data);
  if (labels_path.empty() || data.empty()) {
    return absl::InvalidArgumentError("--labels and --data are required (see --help)");
  }
  const auto start = std::chrono::steady_clock::now();
  EvalSettings settings;
  MOTIONQ_ASSIGN_OR_RETURN(settings.method, ParseMethod(absl::GetFlag(FLAGS_method)));
  FeatureConfig& features = settings.training.features;
  features.window_seconds = absl::GetFlag(FLAGS_window);
  features.stride_seconds = absl::GetFlag(FLAGS_stride);
  MOTIONQ_ASSIGN_OR_RETURN(features.variant, ParseFeatureVariant(absl::GetFlag(FLAGS_variant)));
  MOTIONQ_RETURN_IF_ERROR(ValidateFeatureConfig(features));
  MOTIONQ_ASSIGN_OR_RETURN(settings.training.normalisation,
                           ParseNormalisationKind(absl::GetFlag(FLAGS_normalisation)));
  const std::string covariance = absl::GetFlag(FLAGS_covariance);
  if (covariance != "isotropic" && covariance != "diagonal") {
    return absl::InvalidArgumentError("--covariance must be isotropic or diagonal");
  }
  settings.training.covariance = covariance == "isotropic" ? CovarianceKind::kSharedIsotropic
                                                           : CovarianceKind::kSharedDiagonal;
  settings.training.restarts = absl::GetFlag(FLAGS_restarts);
  settings.training.corner_start = absl::GetFlag(FLAGS_corner_start);
  MOTIONQ_ASSIGN_OR_RETURN(settings.retrieval.metric,
                           ParseHistogramMetric(absl::GetFlag(FLAGS_metric)));
  MOTIONQ_ASSIGN_OR_RETURN(settings.retrieval.rerank, ParseRerank(absl::GetFlag(FLAGS_rerank)));
  settings.retrieval.candidates = absl::GetFlag(FLAGS_rerank_candidates);
  settings.retrieval.dtw.band_fraction = absl::GetFlag(FLAGS_band);
  settings.threads = std::max(1, absl::GetFlag(FLAGS_threads));
  std::vector<unsigned long long> seeds;
  for (absl::string_view token : absl::StrSplit(absl::GetFlag(FLAGS_seeds), ',')) {
    unsigned long long seed;
    if (!absl::SimpleAtoi(token, &seed)) {
      return absl::InvalidArgumentError(absl::StrCat("--seeds: '", token, "' is not a number"));
    }
    seeds.push_back(seed);
  }

  MOTIONQ_ASSIGN_OR_RETURN(std::vector<ListedClip> listed, ReadClipList(labels_path, true));
  std::vector<std::string> categories;
  std::map<std::string, int> category_index;
  std::vector<int> truth;
  for (const ListedClip& clip : listed) {
    auto [it, inserted] = category_index.emplace(clip.category, categories.size());
    if (inserted) categories.push_back(clip.category);
    truth.push_back(it->second);
  }
  LoadOptions load;
  load.features = features;
  load.fps = absl::GetFlag(FLAGS_fps);
  load.keep_motion = settings.method == Method::kKMeans62;
  load.threads = settings.threads;
  MOTIONQ_ASSIGN_OR_RETURN(std::vector<LoadedClip> clips, LoadClips(data, listed, load));
  std::vector<LoadedClip> separate_train;
  std::vector<int> train_truth = truth;
  if (!absl::GetFlag(FLAGS_train).empty()) {
    MOTIONQ_ASSIGN_OR_RETURN(std::vector<ListedClip> train_list,
                             ReadClipList(absl::GetFlag(FLAGS_train), false));
    train_truth.clear();
    for (const ListedClip& clip : train_list) {
      auto it = category_index.find(clip.category);
      train_truth.push_back(it == category_index.end() ? -1 : it->second);
    }
    MOTIONQ_ASSIGN_OR_RETURN(separate_train, LoadClips(data, train_list, load));
  }
  const std::vector<LoadedClip>& train = separate_train.empty() ? clips : separate_train;
  const double load_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // Seeds run concurrently (each leave-one-out then runs single-threaded).
  std::vector<absl::StatusOr<std::vector<int>>> predictions(seeds.size());
  {
    EvalSettings per_seed = settings;
    if (seeds.size() > 1) per_seed.threads = 1;
    std::atomic<size_t> next{0};
    auto work = [&] {
      for (size_t s = next++; s < seeds.size(); s = next++) {
        predictions[s] =
            LeaveOneOutPredictions(clips, truth, train, train_truth, per_seed, seeds[s]);
      }
    };
    std::vector<std::thread> pool;
    const int workers = std::min<int>(settings.threads, static_cast<int>(seeds.size()));
    for (int t = 1; t < workers; ++t) pool.emplace_back(work);
    work();
    for (std::thread& thread : pool) thread.join();
  }
  std::vector<ClassificationReport> runs;
  for (size_t s = 0; s < seeds.size(); ++s) {
    MOTIONQ_RETURN_IF_ERROR(predictions[s].status());
    const std::vector<int>& predicted = *predictions[s];
    if (absl::GetFlag(FLAGS_show_errors)) {
      for (size_t i = 0; i < clips.size(); ++i) {
        if (predicted[i] == truth[i]) continue;
        std::cout << absl::StrFormat("seed %llu: %s (%s) classified as %s\n", seeds[s],
                                     clips[i].listing.clip, categories[truth[i]],
                                     predicted[i] < 0 ? "nothing" : categories[predicted[i]]);
      }
    }
    runs.push_back(Score(categories, truth, predicted));
  }
  const MultiRunReport report = Combine(std::move(runs));
  const std::string title = absl::StrFormat(
      "motionq-eval: %d clips, %d categories; method %s, W %.3g s, S %.3g s, variant %s, "
      "normalisation %s, metric %s, rerank %s (%d candidates, band %.3g), restarts %d",
      static_cast<int>(clips.size()), static_cast<int>(categories.size()),
      std::string(MethodName(settings.method)), features.window_seconds, features.stride_seconds,
      std::string(FeatureVariantName(features.variant)),
      std::string(NormalisationKindName(settings.training.normalisation)),
      std::string(HistogramMetricName(settings.retrieval.metric)),
      std::string(RerankName(settings.retrieval.rerank)), settings.retrieval.candidates,
      settings.retrieval.dtw.band_fraction, settings.training.restarts);
  std::cout << FormatTable(report, title, seeds);
  const double total_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << absl::StrFormat("time: %.2f s (reading and features %.2f s)\n", total_seconds,
                               load_seconds);
  if (!absl::GetFlag(FLAGS_json).empty()) {
    const std::string configuration = absl::StrFormat(
        "{\"method\": \"%s\", \"window_seconds\": %g, \"stride_seconds\": %g, \"variant\": "
        "\"%s\", \"normalisation\": \"%s\", \"metric\": \"%s\", \"rerank\": \"%s\", "
        "\"rerank_candidates\": %d, \"band\": %g, \"restarts\": %d, \"seeds\": \"%s\"}",
        std::string(MethodName(settings.method)), features.window_seconds, features.stride_seconds,
        std::string(FeatureVariantName(features.variant)),
        std::string(NormalisationKindName(settings.training.normalisation)),
        std::string(HistogramMetricName(settings.retrieval.metric)),
        std::string(RerankName(settings.retrieval.rerank)), settings.retrieval.candidates,
        settings.retrieval.dtw.band_fraction, settings.training.restarts,
        absl::GetFlag(FLAGS_seeds));
    std::ofstream out(absl::GetFlag(FLAGS_json));
    out << FormatJson(report, configuration);
    if (!out) {
      return absl::PermissionDeniedError(absl::StrCat(absl::GetFlag(FLAGS_json), ": cannot write"));
    }
  }
  return absl::OkStatus();
}

}  // namespace
}  // namespace motionq::tools

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage(
      "motionq-eval --labels FILE.tsv --data DIR [--json OUT.json] [options]\n"
      "Leave-one-out 1-NN classification of labelled motion clips.");
  absl::ParseCommandLine(argc, argv);
  if (absl::Status status = motionq::tools::Run(); !status.ok()) {
    std::fprintf(stderr, "motionq-eval: %s\n", std::string(status.message()).c_str());
    return status.code() == absl::StatusCode::kInvalidArgument ? 2 : 1;
  }
  return 0;
}
