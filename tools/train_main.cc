// motionq-train: fits a semantic codebook on motion clips and writes it as a codebook file
// (serialized motionq.v1.Codebook).
//
//   motionq-train --data DIR [--list LIST.tsv] --out codebook.pb [--fallback_skeleton 01.asf]
//
// Without --list every *.amc in DIR is used, each with the ASF named by its prefix
// ("07_03.amc" -> "07.asf"), or --fallback_skeleton when that ASF is missing.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/codebook.h"
#include "core/codebook_file.h"
#include "core/status.h"
#include "tools/clip_list.h"
#include "tools/clip_set.h"

ABSL_FLAG(std::string, data, "", "folder holding the clips and skeletons");
ABSL_FLAG(std::string, list, "",
          "clip list (clip[<TAB>category]<TAB>skeleton); default: all *.amc");
ABSL_FLAG(std::string, fallback_skeleton, "", "ASF for clips whose subject has none");
ABSL_FLAG(std::string, out, "", "codebook file to write");
ABSL_FLAG(double, window, 0.5, "window length W in seconds");
ABSL_FLAG(double, stride, 0.125, "window stride S in seconds");
ABSL_FLAG(std::string, variant, "centered-velocity-unwrapped",
          "raw (paper), centered, centered-velocity, centered-velocity-unwrapped");
ABSL_FLAG(std::string, normalisation, "log-zscore", "zscore or log-zscore");
ABSL_FLAG(std::string, covariance, "isotropic", "shared isotropic or diagonal variance");
ABSL_FLAG(unsigned long long, seed, 1, "random seed of the k-means++ starts");
ABSL_FLAG(int, restarts, 8, "k-means++ restarts");
ABSL_FLAG(bool, corner_start, true, "also start EM at the cube corners");
ABSL_FLAG(double, fps, 120.0, "frame rate of the AMC clips");
ABSL_FLAG(int, threads, 2, "worker threads for reading");

namespace motionq::tools {
namespace {

absl::Status Run() {
  const std::string data = absl::GetFlag(FLAGS_data);
  const std::string out = absl::GetFlag(FLAGS_out);
  if (data.empty() || out.empty()) {
    return absl::InvalidArgumentError("--data and --out are required (see --help)");
  }
  const auto start = std::chrono::steady_clock::now();
  TrainingOptions options;
  options.features.window_seconds = absl::GetFlag(FLAGS_window);
  options.features.stride_seconds = absl::GetFlag(FLAGS_stride);
  MOTIONQ_ASSIGN_OR_RETURN(options.features.variant,
                           ParseFeatureVariant(absl::GetFlag(FLAGS_variant)));
  MOTIONQ_RETURN_IF_ERROR(ValidateFeatureConfig(options.features));
  MOTIONQ_ASSIGN_OR_RETURN(options.normalisation,
                           ParseNormalisationKind(absl::GetFlag(FLAGS_normalisation)));
  const std::string covariance = absl::GetFlag(FLAGS_covariance);
  if (covariance != "isotropic" && covariance != "diagonal") {
    return absl::InvalidArgumentError("--covariance must be isotropic or diagonal");
  }
  options.covariance = covariance == "isotropic" ? CovarianceKind::kSharedIsotropic
                                                 : CovarianceKind::kSharedDiagonal;
  options.seed = absl::GetFlag(FLAGS_seed);
  options.restarts = absl::GetFlag(FLAGS_restarts);
  options.corner_start = absl::GetFlag(FLAGS_corner_start);

  std::vector<ListedClip> listed;
  if (absl::GetFlag(FLAGS_list).empty()) {
    MOTIONQ_ASSIGN_OR_RETURN(listed, ListAmcFolder(data, absl::GetFlag(FLAGS_fallback_skeleton)));
  } else {
    MOTIONQ_ASSIGN_OR_RETURN(listed, ReadClipList(absl::GetFlag(FLAGS_list), false));
  }
  LoadOptions load;
  load.features = options.features;
  load.fps = absl::GetFlag(FLAGS_fps);
  load.threads = std::max(1, absl::GetFlag(FLAGS_threads));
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
  absl::SetProgramUsageMessage(
      "motionq-train --data DIR [--list LIST.tsv] --out codebook.pb [options]\n"
      "Fits a semantic codebook on motion clips and writes the codebook file.");
  absl::ParseCommandLine(argc, argv);
  if (absl::Status status = motionq::tools::Run(); !status.ok()) {
    std::fprintf(stderr, "motionq-train: %s\n", std::string(status.message()).c_str());
    return status.code() == absl::StatusCode::kInvalidArgument ? 2 : 1;
  }
  return 0;
}
