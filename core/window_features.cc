#include "core/window_features.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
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

// Where one motion channel goes: frame f of its output column is at out[f * stride].
struct ColumnTarget {
  int channel = 0;
  double* out = nullptr;
  Eigen::Index stride = 0;
};

// Running state of one output column.
struct ColumnState {
  double previous_raw = 0;
  double offset = 0;     // accumulated unwrapping correction
  double reference = 0;  // frame 0's value, subtracted when centring (keeps running sums small)
};

// The first non-finite value among `targets` in `row`, as an error.
absl::Status NonFiniteError(const double* row, int frame, std::span<const ColumnTarget> targets) {
  for (const ColumnTarget& t : targets) {
    if (!std::isfinite(row[t.channel])) {
      return absl::InvalidArgumentError(absl::StrCat("motion value at frame ", frame + 1,
                                                     ", channel ", t.channel, " is not finite"));
    }
  }
  return absl::InternalError("non-finite value not found again");
}

// One pass over the frames in storage order (the motion is row-major), writing every part.
// Columns are grouped by transform (plain, unwrapped angle, velocity) so that the per-value
// loops carry no per-column branches: this pass touches every value once and used to cost as
// much as all the eigen-solves.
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
  // In part order, so that errors name the same channel as a column-by-column scan would.
  std::vector<ColumnTarget> all, plain, unwrapped, velocity;
  for (int p = 0; p < kBodyPartCount; ++p) {
    out[p].values.resize(frames, static_cast<Eigen::Index>(parts.columns[p].size()));
    for (size_t j = 0; j < parts.columns[p].size(); ++j) {
      const int c = parts.columns[p][j];
      const ColumnTarget t{c, out[p].values.data() + j, out[p].values.cols()};
      all.push_back(t);
      if (UsesVelocity(variant) && is_translation[c]) {
        velocity.push_back(t);
      } else if (variant == FeatureVariant::kCenteredVelocityUnwrapped && is_rotation[c]) {
        unwrapped.push_back(t);
      } else {
        plain.push_back(t);
      }
    }
  }
  std::vector<ColumnState> plain_state(plain.size()), unwrapped_state(unwrapped.size()),
      velocity_state(velocity.size());
  for (int f = 0; f < frames; ++f) {
    const double* row = motion.values.data() + static_cast<size_t>(f) * channels;
    bool finite = true;
    for (const ColumnTarget& t : all) finite &= std::isfinite(row[t.channel]);
    if (!finite) return NonFiniteError(row, f, all);
    const Eigen::Index at = f;
    for (size_t i = 0; i < plain.size(); ++i) {
      const double raw = row[plain[i].channel];
      if (f == 0 && centered) plain_state[i].reference = raw;
      plain[i].out[at * plain[i].stride] = raw - plain_state[i].reference;
    }
    for (size_t i = 0; i < unwrapped.size(); ++i) {
      ColumnState& s = unwrapped_state[i];
      const double raw = row[unwrapped[i].channel];
      if (f == 0) {
        s.reference = raw;  // unwrapping implies centring
      } else {
        const double jump = raw - s.previous_raw;
        if (std::abs(jump) > 0.5 * period) s.offset -= period * std::round(jump / period);
      }
      s.previous_raw = raw;
      unwrapped[i].out[at * unwrapped[i].stride] = raw + s.offset - s.reference;
    }
    // The backward difference needs a previous frame: frame 0 takes frame 1's velocity.
    for (size_t i = 0; i < velocity.size(); ++i) {
      ColumnState& s = velocity_state[i];
      const double raw = row[velocity[i].channel];
      const double value = f == 0 ? 0.0 : (raw - s.previous_raw) * velocity_scale;
      if (f == 1) velocity[i].out[0] = value;
      s.previous_raw = raw;
      velocity[i].out[at * velocity[i].stride] = value;
    }
  }
  return absl::OkStatus();
}

// Running sums of x x^T and x over the frames seen so far.
struct RunningSums {
  ColMatrix gram;
  Eigen::VectorXd sum;
};

// Adds the outer products and the sum of `rows` consecutive rows of the row-major frames x d
// matrix `x` to `sums`. Both triangles: full columns vectorise without remainder loops, which
// beats halving the work (and Eigen's blocked rank update, packing included, at d <= 24).
// Four frames per pass over the Gram matrix quarter its loads and stores.
__attribute__((target_clones("avx2", "default"))) void AddFrames(const double* __restrict x,
                                                                 int rows, int d,
                                                                 double* __restrict gram,
                                                                 double* __restrict sum) {
  constexpr int kBlock = 4;
  int f = 0;
  for (; f + kBlock <= rows; f += kBlock) {
    const double* r0 = x + static_cast<std::ptrdiff_t>(f) * d;
    const double* r1 = r0 + d;
    const double* r2 = r1 + d;
    const double* r3 = r2 + d;
    for (int j = 0; j < d; ++j) {
      double* column = gram + static_cast<std::ptrdiff_t>(j) * d;
      const double a0 = r0[j], a1 = r1[j], a2 = r2[j], a3 = r3[j];
      for (int i = 0; i < d; ++i) {
        column[i] += (r0[i] * a0 + r1[i] * a1) + (r2[i] * a2 + r3[i] * a3);
      }
    }
    for (int i = 0; i < d; ++i) sum[i] += (r0[i] + r1[i]) + (r2[i] + r3[i]);
  }
  for (; f < rows; ++f) {
    const double* row = x + static_cast<std::ptrdiff_t>(f) * d;
    for (int j = 0; j < d; ++j) {
      double* column = gram + static_cast<std::ptrdiff_t>(j) * d;
      const double xj = row[j];
      for (int i = 0; i < d; ++i) column[i] += row[i] * xj;
    }
    for (int i = 0; i < d; ++i) sum[i] += row[i];
  }
}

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
  Eigen::MatrixXd window_matrix(d, d);
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(d);
  internal::LargestEigenvalueSolver solver(d);

  int position = 0;
  auto advance_to = [&](int frame) {
    if (frame > position) {
      AddFrames(x.row(position).data(), frame - position, d, running.gram.data(),
                running.sum.data());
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
      snapshot.gram = running.gram;
      snapshot.sum = running.sum;
      ++next_start;
    }
    advance_to(end);
    const RunningSums& start = ring[k % ring_size];
    const double inverse_n = 1.0 / geometry.window_frames;
    if (centered) mean = (running.sum - start.sum) * inverse_n;
    window_matrix = (running.gram - start.gram) * inverse_n;
    if (centered) window_matrix.noalias() -= mean * mean.transpose();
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
