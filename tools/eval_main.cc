// motionq-eval: fits a codebook (or a baseline quantizer) on labelled CMU clips, classifies
// each clip by its nearest other clip (leave-one-out 1-NN) and prints per-category precision
// and recall, their averages and overall accuracy (the paper's Table 1 layout).
//
//   motionq-eval --labels dev.tsv --data cmu/ [--json out.json] [--seeds 1,2,3,4,5] ...
//
// Defaults are the best configuration measured on dev.tsv; see --help for every option.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "tools/classification_report.h"
#include "tools/clip_list.h"
#include "tools/clip_set.h"
#include "tools/eval_methods.h"
#include "tools/search_tuning.h"
#include "tools/training_flags.h"
#include "util/command_line.h"
#include "util/file.h"
#include "util/parallel.h"
#include "util/status.h"

namespace motionq::tools {
namespace {

struct EvalFlags {
  std::string labels;
  std::string data;
  std::string json;
  std::string train;
  std::string method = "sgmmem";
  std::string metric{HistogramMetricName(search::SearchOptions().metric)};
  std::string rerank{search::RerankName(search::SearchOptions().rerank)};
  int rerank_candidates = search::SearchOptions().candidates;
  double band = search::SearchOptions().band_fraction;
  std::string seeds = "1";
  bool show_errors = false;
  bool tune = false;
  std::string bands = "0.05,0.1,0.15,0.2,0.25,0.3";
  std::string candidate_counts = "8,16,32,64";
  int folds = 5;
  TrainingFlags training;
};

void AddEvalFlags(CLI::App& app, EvalFlags* flags) {
  AddText(app, "--labels", &flags->labels, "FILE.tsv",
          "labelled clips: clip<TAB>category<TAB>skeleton")
      ->required();
  AddText(app, "--data", &flags->data, "DIR", "folder holding the clips and skeletons")->required();
  AddText(app, "--json", &flags->json, "FILE", "write the figures as one JSON object to FILE");
  AddText(app, "--train", &flags->train, "FILE.tsv",
          "fit on this clip list instead of the labelled clips");
  AddText(app, "--method", &flags->method, "NAME", "sgmmem, kmeans62, kmeans3 or lvq");
  AddChoice(app, "--metric", &flags->metric, kMetricNames, "NAME", "histogram distance");
  AddChoice(app, "--rerank", &flags->rerank, kRerankNames, "NAME",
            "what ranks the neighbours: DTW over features or symbols, or none (histogram)");
  AddInteger(app, "--rerank-candidates,--rerank_candidates", &flags->rerank_candidates, 0, 100000,
             "N", "0: exact DTW over every clip; N: the N nearest by profile ranked by DTW");
  AddNumber(app, "--band", &flags->band, 0, 1, "FRACTION",
            "DTW Sakoe-Chiba band as a fraction of the length (1: none)");
  AddText(app, "--seeds", &flags->seeds, "N,N,...",
          "comma-separated seeds; several report their mean and spread");
  AddSwitch(app, "--show-errors,--show_errors", &flags->show_errors,
            "list every misclassified clip (per seed)");
  AddSwitch(app, "--tune", &flags->tune,
            "score every --bands x (exact, --candidate-counts) setting and choose the band and "
            "candidates by cross-validation over --folds category-stratified folds");
  AddText(app, "--bands", &flags->bands, "F,F,...", "bands --tune scores");
  AddText(app, "--candidate-counts", &flags->candidate_counts, "N,N,...",
          "approximate candidate counts --tune scores");
  AddInteger(app, "--folds", &flags->folds, 2, 1000, "N", "folds of --tune's cross-validation");
  AddTrainingFlags(app, &flags->training);
}

// A comma-separated list of numbers for `flag`.
template <typename Number>
absl::StatusOr<std::vector<Number>> ParseList(const std::string& flag, const std::string& text) {
  std::vector<Number> values;
  for (absl::string_view token : absl::StrSplit(text, ',')) {
    Number value;
    bool parsed;
    if constexpr (std::is_floating_point_v<Number>) {
      parsed = absl::SimpleAtod(token, &value);
    } else {
      parsed = absl::SimpleAtoi(token, &value);
    }
    if (!parsed) {
      return absl::InvalidArgumentError(
          absl::StrCat(flag, ": '", token, "' is not a number (expected N,N,...)"));
    }
    values.push_back(value);
  }
  return values;
}

std::string SettingName(const SearchSetting& setting) {
  return setting.candidates == 0
             ? absl::StrFormat("exact, band %.3g", setting.band)
             : absl::StrFormat("top-%d, band %.3g", setting.candidates, setting.band);
}

nlohmann::ordered_json ReportJson(const ClassificationReport& report) {
  return {{"average_precision", report.average_precision},
          {"average_recall", report.average_recall},
          {"accuracy", report.accuracy}};
}

// Prints the curve and the nested choices; returns them as JSON.
nlohmann::ordered_json PrintTuning(const TuningResult& tuning, unsigned long long seed) {
  std::cout << absl::StrFormat("seed %llu: leave-one-out 1-NN per setting\n", seed);
  std::cout << absl::StrFormat("  %-22s %9s %9s %9s\n", "setting", "precision", "recall",
                               "accuracy");
  nlohmann::ordered_json curve = nlohmann::ordered_json::array();
  for (const SettingScore& score : tuning.curve) {
    std::cout << absl::StrFormat("  %-22s %9.4f %9.4f %9.4f\n", SettingName(score.setting),
                                 score.report.average_precision, score.report.average_recall,
                                 score.report.accuracy);
    nlohmann::ordered_json point = ReportJson(score.report);
    point["band"] = score.setting.band;
    point["candidates"] = score.setting.candidates;
    curve.push_back(point);
  }
  nlohmann::ordered_json json = {{"seed", seed}, {"curve", curve}};
  const auto print_choice = [&](const char* mode, const NestedChoice& choice) {
    if (choice.chosen.empty()) return;
    std::string chosen;
    nlohmann::ordered_json per_fold = nlohmann::ordered_json::array();
    for (const SearchSetting& setting : choice.chosen) {
      absl::StrAppend(&chosen, chosen.empty() ? "" : "; ", SettingName(setting));
      per_fold.push_back({{"band", setting.band}, {"candidates", setting.candidates}});
    }
    std::cout << absl::StrFormat(
        "seed %llu: %s, cross-validated: precision %.4f, recall %.4f, accuracy %.4f\n"
        "  chosen per fold: %s\n",
        seed, mode, choice.held_out.average_precision, choice.held_out.average_recall,
        choice.held_out.accuracy, chosen);
    nlohmann::ordered_json entry = ReportJson(choice.held_out);
    entry["chosen_per_fold"] = per_fold;
    json[mode] = entry;
  };
  print_choice("exact", tuning.exact);
  print_choice("approximate", tuning.approximate);
  return json;
}

absl::Status Tune(const EvalFlags& flags, const EvalSettings& settings,
                  const std::vector<unsigned long long>& seeds,
                  const std::vector<LoadedClip>& clips, const std::vector<int>& truth,
                  const std::vector<LoadedClip>& train,
                  const std::vector<std::string>& categories) {
  if (settings.method != Method::kSgmmem) {
    return absl::InvalidArgumentError("--tune needs --method sgmmem");
  }
  TuningOptions tuning;
  MOTIONQ_ASSIGN_OR_RETURN(tuning.bands, ParseList<double>("--bands", flags.bands));
  MOTIONQ_ASSIGN_OR_RETURN(tuning.candidate_counts,
                           ParseList<int>("--candidate-counts", flags.candidate_counts));
  tuning.folds = flags.folds;
  tuning.threads = settings.threads;
  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  for (unsigned long long seed : seeds) {
    MOTIONQ_ASSIGN_OR_RETURN(std::vector<search::IndexedClipInfo> indexed,
                             IndexWithCodebook(clips, train, settings, seed));
    tuning.seed = seed;
    MOTIONQ_ASSIGN_OR_RETURN(TuningResult result,
                             TuneSearch(indexed, truth, categories, settings.search, tuning));
    runs.push_back(PrintTuning(result, seed));
  }
  if (!flags.json.empty()) {
    MOTIONQ_RETURN_IF_ERROR(WriteFile(flags.json, runs.dump(2) + "\n"));
  }
  return absl::OkStatus();
}

absl::Status Run(const EvalFlags& flags) {
  const std::string& labels_path = flags.labels;
  const std::string& data = flags.data;
  const auto start = std::chrono::steady_clock::now();
  EvalSettings settings;
  MOTIONQ_ASSIGN_OR_RETURN(settings.method, ParseMethod(flags.method));
  MOTIONQ_ASSIGN_OR_RETURN(settings.training, ToTrainingOptions(flags.training));
  const FeatureConfig& features = settings.training.features;
  MOTIONQ_ASSIGN_OR_RETURN(settings.search.metric, ParseHistogramMetric(flags.metric));
  MOTIONQ_ASSIGN_OR_RETURN(settings.search.rerank, search::ParseRerank(flags.rerank));
  settings.search.candidates = flags.rerank_candidates;
  settings.search.band_fraction = flags.band;
  settings.threads = flags.training.threads;
  MOTIONQ_ASSIGN_OR_RETURN(std::vector<unsigned long long> seeds,
                           ParseList<unsigned long long>("--seeds", flags.seeds));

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
  load.fps = flags.training.fps;
  load.keep_motion = settings.method == Method::kKMeans62;
  load.threads = settings.threads;
  MOTIONQ_ASSIGN_OR_RETURN(std::vector<LoadedClip> clips, LoadClips(data, listed, load));
  std::vector<LoadedClip> separate_train;
  std::vector<int> train_truth = truth;
  if (!flags.train.empty()) {
    MOTIONQ_ASSIGN_OR_RETURN(std::vector<ListedClip> train_list, ReadClipList(flags.train, false));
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

  if (flags.tune) return Tune(flags, settings, seeds, clips, truth, train, categories);

  // Seeds run concurrently (each leave-one-out then runs single-threaded).
  std::vector<absl::StatusOr<std::vector<int>>> predictions(seeds.size());
  {
    EvalSettings per_seed = settings;
    if (seeds.size() > 1) per_seed.threads = 1;
    ParallelFor(seeds.size(), settings.threads, [&](std::size_t s) {
      predictions[s] = LeaveOneOutPredictions(clips, truth, train, train_truth, per_seed, seeds[s]);
    });
  }
  std::vector<ClassificationReport> runs;
  for (size_t s = 0; s < seeds.size(); ++s) {
    MOTIONQ_RETURN_IF_ERROR(predictions[s].status());
    const std::vector<int>& predicted = *predictions[s];
    if (flags.show_errors) {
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
      std::string(HistogramMetricName(settings.search.metric)),
      std::string(search::RerankName(settings.search.rerank)), settings.search.candidates,
      settings.search.band_fraction, settings.training.restarts);
  std::cout << FormatTable(report, title, seeds);
  const double total_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << absl::StrFormat("time: %.2f s (reading and features %.2f s)\n", total_seconds,
                               load_seconds);
  if (!flags.json.empty()) {
    const nlohmann::ordered_json configuration = {
        {"method", MethodName(settings.method)},
        {"window_seconds", features.window_seconds},
        {"stride_seconds", features.stride_seconds},
        {"variant", FeatureVariantName(features.variant)},
        {"normalisation", NormalisationKindName(settings.training.normalisation)},
        {"metric", HistogramMetricName(settings.search.metric)},
        {"rerank", search::RerankName(settings.search.rerank)},
        {"rerank_candidates", settings.search.candidates},
        {"band", settings.search.band_fraction},
        {"restarts", settings.training.restarts},
        {"seeds", flags.seeds}};
    MOTIONQ_RETURN_IF_ERROR(WriteFile(flags.json, FormatJson(report, configuration)));
  }
  return absl::OkStatus();
}

}  // namespace
}  // namespace motionq::tools

int main(int argc, char** argv) {
  motionq::tools::EvalFlags flags;
  motionq::CommandLine line(
      "motionq-eval --labels FILE.tsv --data DIR [--json OUT.json] [options]",
      "Leave-one-out 1-NN classification of labelled motion clips: fits a codebook (or a "
      "baseline quantizer), classifies each clip by its nearest other clip and prints "
      "per-category precision and recall, their averages and the overall accuracy.");
  motionq::tools::AddEvalFlags(line.app(), &flags);
  if (std::optional<int> exit_status = line.ParseMain(argc, argv)) return *exit_status;
  if (absl::Status status = motionq::tools::Run(flags); !status.ok()) {
    std::fprintf(stderr, "motionq-eval: %s\n", std::string(status.message()).c_str());
    return status.code() == absl::StatusCode::kInvalidArgument ? 2 : 1;
  }
  return 0;
}
