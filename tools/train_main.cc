// motionq-train: fits a semantic codebook on motion clips and writes it as a codebook file
// (serialized motionq.v1.Codebook).
//
//   motionq-train --data DIR [--list LIST.tsv] --out codebook.pb [--fallback-skeleton 01.asf]
//
// Without --list every *.amc in DIR is used, each with the ASF named by its prefix
// ("07_03.amc" -> "07.asf"), or --fallback-skeleton when that ASF is missing.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/codebook.h"
#include "core/codebook_file.h"
#include "tools/clip_list.h"
#include "tools/clip_set.h"
#include "tools/training_flags.h"
#include "util/command_line.h"
#include "util/status.h"

namespace motionq::tools {
namespace {

struct TrainFlags {
  std::string data;
  std::string list;
  std::string fallback_skeleton;
  std::string out;
  std::uint64_t seed = 1;
  TrainingFlags training;
};

void AddTrainFlags(CLI::App& app, TrainFlags* flags) {
  AddText(app, "--data", &flags->data, "DIR", "folder holding the clips and skeletons")->required();
  AddText(app, "--list", &flags->list, "FILE.tsv",
          "clip list (clip[<TAB>category]<TAB>skeleton); default: every *.amc in --data");
  AddText(app, "--fallback-skeleton,--fallback_skeleton", &flags->fallback_skeleton, "FILE.asf",
          "ASF for clips whose subject has none");
  AddText(app, "--out", &flags->out, "FILE.pb", "codebook file to write")->required();
  AddInteger(app, "--seed", &flags->seed, std::uint64_t{0}, UINT64_MAX, "N",
             "random seed of the k-means++ starts");
  AddTrainingFlags(app, &flags->training);
}

absl::Status Run(const TrainFlags& flags) {
  const std::string& data = flags.data;
  const std::string& out = flags.out;
  const auto start = std::chrono::steady_clock::now();
  MOTIONQ_ASSIGN_OR_RETURN(TrainingOptions options, ToTrainingOptions(flags.training));
  options.seed = flags.seed;

  std::vector<ListedClip> listed;
  if (flags.list.empty()) {
    MOTIONQ_ASSIGN_OR_RETURN(listed, ListAmcFolder(data, flags.fallback_skeleton));
  } else {
    MOTIONQ_ASSIGN_OR_RETURN(listed, ReadClipList(flags.list, false));
  }
  LoadOptions load;
  load.features = options.features;
  load.fps = flags.training.fps;
  load.threads = flags.training.threads;
  MOTIONQ_ASSIGN_OR_RETURN(std::vector<LoadedClip> clips, LoadClips(data, listed, load));
  std::vector<FeatureMatrix> features;
  long long frames = 0;
  for (LoadedClip& clip : clips) {
    frames += clip.frame_count;
    features.push_back(std::move(clip.features));
  }
  MOTIONQ_ASSIGN_OR_RETURN(Codebook codebook, Codebook::Train(features, options));
  MOTIONQ_RETURN_IF_ERROR(WriteCodebookFile(out, codebook));

  const TrainingSummary& summary = codebook.summary();
  std::cout << absl::StrFormat(
      "wrote %s: %d clips, %lld frames, %lld windows; seed %llu, %d restarts; log-likelihood "
      "%.2f after %d EM iterations (%s); %.2f s\n",
      out, summary.clip_count, frames, static_cast<long long>(summary.window_count),
      static_cast<unsigned long long>(summary.seed), summary.restarts, summary.log_likelihood,
      summary.iterations, summary.converged ? "converged" : "iteration cap",
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  for (int s = 0; s < kSymbolCount; ++s) {
    std::cout << absl::StrFormat("  %-4s weight %.4f mean (%+.3f, %+.3f, %+.3f)\n",
                                 std::string(SymbolName(static_cast<Symbol>(s))),
                                 codebook.weights()[s], codebook.means()(s, 0),
                                 codebook.means()(s, 1), codebook.means()(s, 2));
  }
  return absl::OkStatus();
}

}  // namespace
}  // namespace motionq::tools

int main(int argc, char** argv) {
  motionq::tools::TrainFlags flags;
  motionq::CommandLine line(
      "motionq-train --data DIR [--list LIST.tsv] --out codebook.pb [options]",
      "Fits a semantic codebook on motion clips and writes the codebook "
      "file (a serialized motionq.v1.Codebook).");
  motionq::tools::AddTrainFlags(line.app(), &flags);
  if (std::optional<int> exit_status = line.ParseMain(argc, argv)) return *exit_status;
  if (absl::Status status = motionq::tools::Run(flags); !status.ok()) {
    std::fprintf(stderr, "motionq-train: %s\n", std::string(status.message()).c_str());
    return status.code() == absl::StatusCode::kInvalidArgument ? 2 : 1;
  }
  return 0;
}
