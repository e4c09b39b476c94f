#include "core/window_features.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "core/internal/largest_eigenvalue.h"
#include "core/status.h"

namespace motionq {
namespace {

using ColMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor>;

bool IsCentered(FeatureVariant variant) { return variant != FeatureVariant::kRaw; }
bool UsesVelocity(FeatureVariant variant) {
  return variant == FeatureVariant::kCenteredVelocity ||
         variant == FeatureVariant::kCenteredVelocityUnwrapped;
}

// The columns of one body part, transformed per the variant, as a frames x d matrix.
struct PartData {
  RowMatrixXd values;
};

// Velocity in length units per kVelocityTimeUnit seconds: the CMU capture interval, so at CMU
// rates it is the per-frame displacement. Per second, translation would outweigh every angle of
// the torso (a walk covers ~100 units/s); per frame, it would depend on the rate.
constexpr double kVelocityTimeUnit = 1.0 / 120.0;

// How one output column is derived from its motion channel, with its running state.
struct ColumnTransform {
  int channel = 0;
  double* out = nullptr;  // frame 0 of the output column; frame f at out[f * stride]
  Eigen::Index stride = 0;
  bool unwrap = false;    // remove full-turn jumps so consecutive values differ < half a turn
  bool velocity = false;  // backward difference; frame 0 takes frame 1's velocity
  double previous_raw = 0;
  double offset = 0;     // accumulated unwrapping correction
  double reference = 0;  // first value, subtracted when centring (keeps running sums small)
};

// One pass over the frames in storage order (the motion is row-major), writing every part.
absl::Status BuildPartData(const Motion& motion, const BodyPartChannels& parts,
                           FeatureVariant variant, std::array<PartData, kBodyPartCount>& out) {
  const int frames = motion.frame_count();
  const int channels = motion.channel_count;
  std::vector<char> is_translation(channels, 0), is_rotation(channels, 0);
  for (int c : parts.root_translation_columns) is_translation[c] = 1;
  for (int c : parts.rotation_columns) is_rotation[c] = 1;
  const double period = motion.angle_unit == AngleUnit::kDegrees ? 360.0 : 2 * std::numbers::pi;
  const double velocity_scale = motion.fps * kVelocityTimeUnit;
  const bool centered = IsCentered(variant);
  std::vector<ColumnTransform> transforms;
  for (int p = 0; p < kBodyPartCount; ++p) {
    out[p].values.resize(frames, static_cast<Eigen::Index>(parts.columns[p].size()));
    for (size_t j = 0; j < parts.columns[p].size(); ++j) {
      const int c = parts.columns[p][j];
      ColumnTransform t;
      t.channel = c;
      t.out = out[p].values.data() + j;
      t.stride = out[p].values.cols();
      t.unwrap = variant == FeatureVariant::kCenteredVelocityUnwrapped && is_rotation[c];
      t.velocity = UsesVelocity(variant) && is_translation[c];
      transforms.push_back(t);
    }
  }
  for (int f = 0; f < frames; ++f) {
    const double* row = motion.values.data() + static_cast<size_t>(f) * channels;
    for (ColumnTransform& t : transforms) {
      const double raw = row[t.channel];
      if (!std::isfinite(raw)) {
        return absl::InvalidArgumentError(absl::StrCat("motion value at frame ", f + 1,
                                                       ", channel ", t.channel, " is not finite"));
      }
      double value = raw;
      if (t.unwrap) {
        if (f > 0) {
          const double jump = raw - t.previous_raw;
          if (std::abs(jump) > 0.5 * period) t.offset -= period * std::round(jump / period);
        }
        value = raw + t.offset;
      }
      if (t.velocity) {
        value = f == 0 ? 0.0 : (raw - t.previous_raw) * velocity_scale;
        if (f == 1) t.out[0] = value - t.reference;
      }
      t.previous_raw = raw;
      if (centered) {
        if (f == 0) t.reference = value;
        value -= t.reference;
      }
      t.out[f * t.stride] = value;
    }
  }
  return absl::OkStatus();
}

// Running sums of x x^T (lower triangle) and x over the frames seen so far.
struct RunningSums {
  ColMatrix gram;
  Eigen::VectorXd sum;
};

// Sigma1 / sqrt(n) of every window of one part, from prefix sums: the window [s, e) has
// Gram = P(e) - P(s). Snapshots P(s) wait in a ring until their window ends.
void PartFeatures(const RowMatrixXd& x, const WindowGeometry& geometry, bool centered, int column,
                  FeatureMatrix& features) {
  const int d = static_cast<int>(x.cols());
  const int window_count = geometry.window_count;
  const int ring_size = geometry.window_frames / geometry.stride_frames + 2;
  std::vector<RunningSums> ring(ring_size);
  for (RunningSums& snapshot : ring) {
    snapshot.gram.setZero(d, d);
    snapshot.sum.setZero(d);
  }
  RunningSums running{ColMatrix::Zero(d, d), Eigen::VectorXd::Zero(d)};
  ColMatrix window_matrix(d, d);
  internal::LargestEigenvalueSolver solver(d);

  int position = 0;
  auto advance_to = [&](int frame) {
    if (frame > position) {
      auto block = x.middleRows(position, frame - position);
      running.gram.selfadjointView<Eigen::Lower>().rankUpdate(block.transpose());
      running.sum.noalias() += block.colwise().sum().transpose();
      position = frame;
    }
  };
  int next_start = 0;
  for (int k = 0; k < window_count; ++k) {
    const int end = k * geometry.stride_frames + geometry.window_frames;
    // Snapshot every window start up to this window's end.
    while (next_start < window_count && next_start * geometry.stride_frames <= end) {
      advance_to(next_start * geometry.stride_frames);
      RunningSums& snapshot = ring[next_start % ring_size];
      snapshot.gram.triangularView<Eigen::Lower>() = running.gram;
      snapshot.sum = running.sum;
      ++next_start;
    }
    advance_to(end);
    const RunningSums& start = ring[k % ring_size];
    const double n = geometry.window_frames;
    window_matrix.triangularView<Eigen::Lower>() = (running.gram - start.gram) * (1.0 / n);
    if (centered) {
      const Eigen::VectorXd mean = (running.sum - start.sum) * (1.0 / n);
      window_matrix.selfadjointView<Eigen::Lower>().rankUpdate(mean, -1.0);
    }
    window_matrix.triangularView<Eigen::StrictlyUpper>() = window_matrix.transpose();
    features(k, column) = std::sqrt(std::max(0.0, solver.Solve(window_matrix)));
  }
}

}  // namespace

std::string_view FeatureVariantName(FeatureVariant variant) {
  switch (variant) {
    case FeatureVariant::kRaw:
      return "raw";
    case FeatureVariant::kCentered:
      return "centered";
    case FeatureVariant::kCenteredVelocity:
      return "centered-velocity";
    case FeatureVariant::kCenteredVelocityUnwrapped:
      return "centered-velocity-unwrapped";
  }
  return "unknown";
}

absl::StatusOr<FeatureVariant> ParseFeatureVariant(std::string_view name) {
  for (FeatureVariant variant :
       {FeatureVariant::kRaw, FeatureVariant::kCentered, FeatureVariant::kCenteredVelocity,
        FeatureVariant::kCenteredVelocityUnwrapped}) {
    if (name == FeatureVariantName(variant)) return variant;
  }
  return absl::InvalidArgumentError(
      absl::StrCat("unknown feature variant '", std::string(name),
                   "' (expected raw, centered, centered-velocity or centered-velocity-unwrapped)"));
}

absl::Status ValidateFeatureConfig(const FeatureConfig& config) {
  if (!std::isfinite(config.window_seconds) || config.window_seconds <= 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("window length must be positive seconds, got ", config.window_seconds));
  }
  if (!std::isfinite(config.stride_seconds) || config.stride_seconds <= 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("window stride must be positive seconds, got ", config.stride_seconds));
  }
  return absl::OkStatus();
}

absl::StatusOr<WindowGeometry> ComputeWindowGeometry(int frame_count, double fps,
                                                     const FeatureConfig& config) {
  MOTIONQ_RETURN_IF_ERROR(ValidateFeatureConfig(config));
  if (!std::isfinite(fps) || fps <= 0) {
    return absl::InvalidArgumentError(absl::StrCat("frame rate must be positive, got ", fps));
  }
  if (frame_count < 1) return absl::InvalidArgumentError("motion has no frames");
  // Frame counts beyond int range are rejected by the caller's frame_count type already; clamp
  // absurd seconds so the conversion cannot overflow.
  auto to_frames = [fps](double seconds) {
    return static_cast<int>(std::clamp(std::round(seconds * fps), 1.0, 1e9));
  };
  WindowGeometry geometry;
  geometry.window_frames = to_frames(config.window_seconds);
  geometry.stride_frames = to_frames(config.stride_seconds);
  if (frame_count < geometry.window_frames) {
    geometry.window_frames = frame_count;
    geometry.window_count = 1;
  } else {
    geometry.window_count = 1 + (frame_count - geometry.window_frames) / geometry.stride_frames;
  }
  return geometry;
}

absl::StatusOr<FeatureMatrix> ExtractFeatures(const Motion& motion, const Skeleton& skeleton,
                                              const FeatureConfig& config, const BodyPartMap& map) {
  MOTIONQ_ASSIGN_OR_RETURN(BodyPartChannels parts, ResolveBodyParts(skeleton, map));
  return ExtractFeatures(motion, parts, config);
}

absl::StatusOr<FeatureMatrix> ExtractFeatures(const Motion& motion, const BodyPartChannels& parts,
                                              const FeatureConfig& config) {
  if (motion.channel_count != parts.channel_count) {
    return absl::InvalidArgumentError(absl::StrCat("motion has ", motion.channel_count,
                                                   " channels but the skeleton has ",
                                                   parts.channel_count));
  }
  if (motion.channel_count > 0 && motion.values.size() % motion.channel_count != 0) {
    return absl::InvalidArgumentError(absl::StrCat("motion holds ", motion.values.size(),
                                                   " values, not a multiple of its ",
                                                   motion.channel_count, " channels"));
  }
  MOTIONQ_ASSIGN_OR_RETURN(WindowGeometry geometry,
                           ComputeWindowGeometry(motion.frame_count(), motion.fps, config));
  std::array<PartData, kBodyPartCount> data;
  MOTIONQ_RETURN_IF_ERROR(BuildPartData(motion, parts, config.variant, data));
  FeatureMatrix features(geometry.window_count, 3);
  for (int p = 0; p < kBodyPartCount; ++p) {
    PartFeatures(data[p].values, geometry, IsCentered(config.variant), p, features);
  }
  return features;
}

}  // namespace motionq
