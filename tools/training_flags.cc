#include "tools/training_flags.h"

#include "absl/strings/str_cat.h"

namespace motionq::tools {
namespace {

constexpr OptionName kCovariances[] = {{"isotropic"}, {"diagonal"}};

// The core's message for a rejected value, prefixed with the flag that gave it.
absl::Status FlagError(const char* flag, const absl::Status& status) {
  return absl::InvalidArgumentError(absl::StrCat(flag, ": ", status.message()));
}

}  // namespace

void AddTrainingFlags(CLI::App& app, TrainingFlags* flags) {
  AddNumber(app, "--window", &flags->window_seconds, 1e-3, 60, "SECONDS", "window length W");
  AddNumber(app, "--stride", &flags->stride_seconds, 1e-3, 60, "SECONDS", "window stride S");
  AddText(app, "--variant", &flags->variant, "NAME",
          "window features: raw (the paper's), centered, centered-velocity or "
          "centered-velocity-unwrapped");
  AddInteger(app, "--feature-version", &flags->feature_version, kChannelValueFeatures,
             kJointRotationFeatures, "N",
             "frame matrix the windows are cut from: 1, the AMC channel values (the paper's); 2, "
             "joint rotations from forward kinematics (ASF/AMC and BVH alike)");
  AddText(app, "--normalisation", &flags->normalisation, "NAME", "zscore or log-zscore");
  AddChoice(app, "--covariance", &flags->covariance, kCovariances, "KIND",
            "shared variance of the mixture's components");
  AddInteger(app, "--restarts", &flags->restarts, 0, 1000, "N", "k-means++ restarts");
  AddSwitch(app, "--corner-start,--corner_start", &flags->corner_start,
            "also start EM at the cube corners (--corner-start=false: do not)");
  AddNumber(app, "--fps", &flags->fps, 1, 10000, "FPS", "frame rate of the AMC clips");
  AddInteger(app, "--threads", &flags->threads, 1, 256, "N", "worker threads");
}

absl::StatusOr<TrainingOptions> ToTrainingOptions(const TrainingFlags& flags) {
  TrainingOptions options;
  options.features.window_seconds = flags.window_seconds;
  options.features.stride_seconds = flags.stride_seconds;
  absl::StatusOr<FeatureVariant> variant = ParseFeatureVariant(flags.variant);
  if (!variant.ok()) return FlagError("--variant", variant.status());
  options.features.variant = *variant;
  options.features.version = flags.feature_version;
  absl::StatusOr<NormalisationKind> normalisation = ParseNormalisationKind(flags.normalisation);
  if (!normalisation.ok()) return FlagError("--normalisation", normalisation.status());
  options.normalisation = *normalisation;
  options.covariance = flags.covariance == "diagonal" ? CovarianceKind::kSharedDiagonal
                                                      : CovarianceKind::kSharedIsotropic;
  options.restarts = flags.restarts;
  options.corner_start = flags.corner_start;
  return options;
}

}  // namespace motionq::tools
