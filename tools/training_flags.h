// The flags motionq-eval and motionq-train share: window features, codebook fitting and clip
// reading. Add them with AddTrainingFlags, then turn them into options with ToTrainingOptions
// (INVALID_ARGUMENT naming the flag for a value the core rejects). Not thread-safe.
#ifndef MOTIONQ_TOOLS_TRAINING_FLAGS_H_
#define MOTIONQ_TOOLS_TRAINING_FLAGS_H_

#include <string>

#include "absl/status/statusor.h"
#include "core/codebook.h"
#include "util/command_line.h"

namespace motionq::tools {

struct TrainingFlags {
  double window_seconds = 0.5;
  double stride_seconds = 0.125;
  std::string variant = "centered-velocity-unwrapped";
  int feature_version = kChannelValueFeatures;
  std::string normalisation = "log-zscore";
  std::string covariance = "isotropic";
  int restarts = 8;
  bool corner_start = true;
  double fps = 120;
  int threads = 2;
};

void AddTrainingFlags(CLI::App& app, TrainingFlags* flags);

// Every TrainingOptions field the flags set (seed, iteration caps and floors keep their
// defaults).
absl::StatusOr<TrainingOptions> ToTrainingOptions(const TrainingFlags& flags);

}  // namespace motionq::tools

#endif  // MOTIONQ_TOOLS_TRAINING_FLAGS_H_
