// Spatial features: per sliding window and body part, the largest singular value of the
// window's W x d sub-matrix (the paper's section 3), giving 3 numbers per window.
//
// Window W and stride S are given in seconds and converted with the clip's fps
// (round to nearest, at least 1 frame), and every singular value is divided by sqrt(window
// frames), i.e. it is the root-mean-square magnitude along the principal direction. A 60 fps and
// a 120 fps recording of the same motion therefore give nearly the same features.
//
// Windows start at frames 0, S, 2S, ... and the last window ends at or before the last frame;
// trailing frames shorter than one stride are not covered. A clip SHORTER THAN ONE WINDOW (but
// with at least one frame) yields exactly one short window over all its frames; an empty clip
// is an InvalidArgument error.
//
// The largest singular value is computed without an SVD: sigma1^2 is the largest eigenvalue of
// the d x d Gram matrix, and Gram matrices of consecutive windows come from running (prefix)
// sums of per-frame outer products, then a warm-started restarted Lanczos iteration.
//
// Functions are pure and thread-safe.
#ifndef MOTIONQ_CORE_WINDOW_FEATURES_H_
#define MOTIONQ_CORE_WINDOW_FEATURES_H_

#include <cstdint>
#include <string_view>

#include "absl/status/statusor.h"
#include "core/body_parts.h"
#include "core/motion.h"
#include "core/skeleton.h"
#include "core/symbol.h"

namespace motionq {

enum class FeatureVariant : std::uint8_t {
  kRaw,                        // paper-faithful: raw channel values
  kCentered,                   // each window's per-channel mean subtracted
  kCenteredVelocity,           // centred; root translation as velocity (units per 1/120 s)
  kCenteredVelocityUnwrapped,  // as kCenteredVelocity, Euler angles unwrapped over time
};

// "raw", "centered", "centered-velocity", "centered-velocity-unwrapped".
std::string_view FeatureVariantName(FeatureVariant variant);
absl::StatusOr<FeatureVariant> ParseFeatureVariant(std::string_view name);

// The frame matrix the windows are cut from. Version 1: the clip's AMC channel values (ASF/AMC
// clips only). Version 2: joint rotations (core/rig_features.h), the same for an ASF/AMC and a
// BVH clip of one motion.
inline constexpr int kChannelValueFeatures = 1;
inline constexpr int kJointRotationFeatures = 2;

struct FeatureConfig {
  double window_seconds = 0.5;
  double stride_seconds = 0.125;
  FeatureVariant variant = FeatureVariant::kCenteredVelocityUnwrapped;
  int version = kChannelValueFeatures;
  friend bool operator==(const FeatureConfig&, const FeatureConfig&) = default;
};

// InvalidArgument unless window and stride are finite and positive and the version is 1 or 2.
absl::Status ValidateFeatureConfig(const FeatureConfig& config);

struct WindowGeometry {
  int window_frames = 0;  // frames in each window (the clip length for one short window)
  int stride_frames = 0;
  int window_count = 0;
};

// InvalidArgument for a bad config, a non-positive or non-finite fps, or frame_count < 1.
absl::StatusOr<WindowGeometry> ComputeWindowGeometry(int frame_count, double fps,
                                                     const FeatureConfig& config);

// One row per window: (torso, arms, legs), under config.version. InvalidArgument when the
// motion's channel count does not match the skeleton, when it holds a non-finite value, or as
// above.
absl::StatusOr<FeatureMatrix> ExtractFeatures(const Motion& motion, const Skeleton& skeleton,
                                              const FeatureConfig& config,
                                              const BodyPartMap& map = CmuBodyPartMap());
// The windows of a frame matrix whose part columns are `parts` (version 1's channel values, or
// version 2's rows from core/rig_features.h); config.version is not consulted.
absl::StatusOr<FeatureMatrix> ExtractFeatures(const Motion& motion, const BodyPartChannels& parts,
                                              const FeatureConfig& config);

}  // namespace motionq

#endif  // MOTIONQ_CORE_WINDOW_FEATURES_H_
