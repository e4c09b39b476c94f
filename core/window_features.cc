#include "core/window_features.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "core/feature_layout.h"
#include "core/internal/double4.h"
#include "core/internal/largest_eigenvalue.h"
#include "util/status.h"

namespace motionq {
namespace {

using ColMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor>;

bool IsCentered(FeatureVariant variant) { return variant != FeatureVariant::kRaw; }
bool UsesVelocity(FeatureVariant variant) {
  return variant == FeatureVariant::kCenteredVelocity ||
         variant == FeatureVariant::kCenteredVelocityUnwrapped;
}

// The columns of one body part, transformed per the variant, as a frames x d matrix; zero
// columns pad d to a multiple of 4 so that the kernels below run whole Double4s. A zero column
// adds a zero row and column to every Gram matrix, which leaves its largest eigenvalue alone.
struct PartData {
  RowMatrixXd values;
};

// Velocity in length units per kVelocityTimeUnit seconds: the CMU capture interval, so at CMU
// rates it is the per-frame displacement. Per second, translation would outweigh every angle of
// the torso (a walk covers ~100 units/s); per frame, it would depend on the rate.
constexpr double kVelocityTimeUnit = 1.0 / 120.0;

// One part's per-column transform as Double4 lanes over its padded columns, so that every
// value of a frame takes the same branch-free path
//   value = ((raw + offset) - reference) * keep + (raw - previous) * velocity_scale.
// Plain columns have offset 0 and keep 1; unwrapped angles collect whole turns in `offset`
// (the only lanes whose half_turn is finite); root translation as velocity has keep 0. The
// reference is frame 0's value when centring (it keeps the running sums small), else 0.
// Padding lanes read the first column's channel and give 0 (keep and velocity_scale 0).
struct PartTransform {
  explicit PartTransform(int padded_width)
      : channels(padded_width),
        raw(padded_width),
        previous(padded_width),
        jump(padded_width),
        offset(padded_width),
        reference(padded_width),
        keep(padded_width),
        velocity_scale(padded_width),
        half_turn(padded_width, std::numeric_limits<double>::infinity()) {}

  int width = 0;              // columns before padding
  std::vector<int> channels;  // motion channel per column
  std::vector<double> raw;    // this frame's values, gathered from the motion row
  std::vector<double> previous, jump, offset, reference, keep, velocity_scale, half_turn;
};

// Writes one frame of one part to `out` (padded width). Locals hold the arrays' addresses:
// through the members, every store would make the compiler reload them.
__attribute__((target_clones("avx2", "default"))) void TransformFrame(const double* row,
                                                                      double period,
                                                                      PartTransform& t,
                                                                      double* out) {
  using internal::AsDouble4;
  using internal::Double4;
  const int vectors = static_cast<int>(t.raw.size()) / internal::kDouble4Lanes;
  const int* __restrict channels = t.channels.data();
  Double4* __restrict raw4 = AsDouble4(t.raw.data());
  Double4* __restrict previous4 = AsDouble4(t.previous.data());
  Double4* __restrict jump4 = AsDouble4(t.jump.data());
  const Double4* __restrict half_turn4 = AsDouble4(t.half_turn.data());
  // Jumps first: a wrapped angle must move its offset before its value is written.
  decltype(Double4{} > Double4{}) turned{};
  for (int v = 0; v < vectors; ++v) {
    const int* c = channels + v * internal::kDouble4Lanes;
    const Double4 raw = {row[c[0]], row[c[1]], row[c[2]], row[c[3]]};
    const Double4 step = raw - previous4[v];
    raw4[v] = raw;
    jump4[v] = step;
    previous4[v] = raw;
    turned = turned | (step > half_turn4[v]) | (step < -half_turn4[v]);
  }
  if (turned[0] | turned[1] | turned[2] | turned[3]) {  // rare: some angle wrapped around
    for (int j = 0; j < t.width; ++j) {
      if (std::abs(t.jump[j]) > t.half_turn[j]) {
        t.offset[j] -= period * std::round(t.jump[j] / period);
      }
    }
  }
  const Double4* __restrict offset4 = AsDouble4(t.offset.data());
  const Double4* __restrict reference4 = AsDouble4(t.reference.data());
  const Double4* __restrict keep4 = AsDouble4(t.keep.data());
  const Double4* __restrict velocity_scale4 = AsDouble4(t.velocity_scale.data());
  Double4* __restrict out4 = AsDouble4(out);
  for (int v = 0; v < vectors; ++v) {
    out4[v] = ((raw4[v] + offset4[v]) - reference4[v]) * keep4[v] + jump4[v] * velocity_scale4[v];
  }
}

// The first non-finite value among `channels` in `row`, as an error.
absl::Status NonFiniteError(const double* row, int frame, std::span<const int> channels) {
  for (int c : channels) {
    if (!std::isfinite(row[c])) {
      return absl::InvalidArgumentError(
          absl::StrCat("motion value at frame ", frame + 1, ", channel ", c, " is not finite"));
    }
  }
  return absl::InternalError("non-finite value not found again");
}

// Whether all `n` values are finite, in one branch-free pass: 0 * v is NaN exactly for a
// non-finite v, and the NaN survives the sums.
__attribute__((target_clones("avx2", "default"))) bool AllFinite(const double* values, size_t n) {
  internal::Double4 probe{};
  size_t i = 0;
  for (; i + internal::kDouble4Lanes <= n; i += internal::kDouble4Lanes) {
    probe += *internal::AsDouble4(values + i) * 0.0;
  }
  double tail = 0;
  for (; i < n; ++i) tail += 0.0 * values[i];
  return (probe[0] + probe[1]) + (probe[2] + probe[3]) + tail == 0;
}

// One pass over the frames in storage order (the motion is row-major), writing every part.
// This pass touches every value, so a plain loop per kind of column costs as much as all the
// eigen-solves: hence one vectorised path for all columns (PartTransform).
absl::Status BuildPartData(const Motion& motion, const BodyPartChannels& parts,
                           FeatureVariant variant, std::array<PartData, kBodyPartCount>& out) {
  const int frames = motion.frame_count();
  const int channels = motion.channel_count;
  std::vector<char> is_translation(channels, 0), is_rotation(channels, 0);
  for (int c : parts.root_translation_columns) is_translation[c] = 1;
  for (int c : parts.rotation_columns) is_rotation[c] = 1;
  const double period = motion.angle_unit == AngleUnit::kDegrees ? 360.0 : 2 * std::numbers::pi;
  const double* first_row = motion.values.data();
  // In part order, so that errors name the same channel as a column-by-column scan would.
  std::vector<int> used;
  std::vector<PartTransform> transforms;
  for (int p = 0; p < kBodyPartCount; ++p) {
    const int width = static_cast<int>(parts.columns[p].size());
    out[p].values.resize(frames, internal::PadToDouble4(width));
    PartTransform& t = transforms.emplace_back(static_cast<int>(out[p].values.cols()));
    t.width = width;
    for (int j = 0; j < static_cast<int>(t.channels.size()); ++j) {
      t.channels[j] = parts.columns[p][j < width ? j : 0];
      t.previous[j] = first_row[t.channels[j]];
    }
    for (int j = 0; j < width; ++j) {
      const int c = parts.columns[p][j];
      used.push_back(c);
      if (UsesVelocity(variant) && is_translation[c]) {
        t.velocity_scale[j] = motion.fps * kVelocityTimeUnit;  // keep stays 0
      } else {
        t.keep[j] = 1;
        if (variant == FeatureVariant::kCenteredVelocityUnwrapped && is_rotation[c]) {
          t.reference[j] = first_row[c];
          t.half_turn[j] = 0.5 * period;
        } else if (IsCentered(variant)) {
          t.reference[j] = first_row[c];
        }
      }
    }
  }
  // The exact check, which skips channels no part uses, only when the quick one fires.
  if (!AllFinite(motion.values.data(), motion.values.size())) {
    for (int f = 0; f < frames; ++f) {
      const double* row = motion.values.data() + static_cast<size_t>(f) * channels;
      const auto bad = [row](int c) { return !std::isfinite(row[c]); };
      if (std::any_of(used.begin(), used.end(), bad)) return NonFiniteError(row, f, used);
    }
  }
  for (int f = 0; f < frames; ++f) {
    const double* row = motion.values.data() + static_cast<size_t>(f) * channels;
    for (int p = 0; p < kBodyPartCount; ++p) {
      TransformFrame(row, period, transforms[p], out[p].values.row(f).data());
    }
  }
  // The backward difference needs a previous frame: frame 0 takes frame 1's velocity.
  if (frames > 1) {
    for (int p = 0; p < kBodyPartCount; ++p) {
      for (int j = 0; j < transforms[p].width; ++j) {
        if (transforms[p].velocity_scale[j] != 0) out[p].values(0, j) = out[p].values(1, j);
      }
    }
  }
  return absl::OkStatus();
}

// Running sums of x x^T and x over the frames seen so far; `gram` holds the upper triangle
// only (see AddFrames).
struct RunningSums {
  ColMatrix gram;
  Eigen::VectorXd sum;
};

// Rows 0 to j of column j, rounded up to whole Double4s: the upper triangle of a d x d matrix
// (d a multiple of 4) plus a sliver below the diagonal, at about 60% of the full work for
// d = 16 to 24. The lower triangle is mirrored once per window instead (WindowMatrix).
int UpperVectors(int j) { return j / internal::kDouble4Lanes + 1; }

// Adds the outer products (upper triangle, see UpperVectors) and the sum of `rows` consecutive
// rows of the row-major frames x d matrix `x` (d a multiple of 4) to `gram` and `sum`; this
// beats Eigen's blocked rank update (packing included) at d <= 24. Eight frames per pass over
// the Gram matrix cut its loads and stores to an eighth; `zero_row` (d zeros) pads the last
// pass, which is cheaper than single-frame passes for the few left over.
__attribute__((target_clones("avx2", "default"))) void AddFrames(const double* __restrict x,
                                                                 int rows, int d,
                                                                 const double* __restrict zero_row,
                                                                 double* __restrict gram,
                                                                 double* __restrict sum) {
  using internal::AsDouble4;
  using internal::Double4;
  constexpr int kFramesPerPass = 8;
  const int vectors = d / internal::kDouble4Lanes;
  for (int f = 0; f < rows; f += kFramesPerPass) {
    const double* r[kFramesPerPass];
    for (int k = 0; k < kFramesPerPass; ++k) {
      r[k] = f + k < rows ? x + static_cast<std::ptrdiff_t>(f + k) * d : zero_row;
    }
    for (int j = 0; j < d; ++j) {
      Double4* column = AsDouble4(gram + static_cast<std::ptrdiff_t>(j) * d);
      Double4 factor[kFramesPerPass];  // x_j of each frame, in every lane
#pragma GCC unroll 8
      for (int k = 0; k < kFramesPerPass; ++k) factor[k] = Double4{} + r[k][j];
      for (int v = 0; v < UpperVectors(j); ++v) {
        Double4 products = AsDouble4(r[0])[v] * factor[0];
#pragma GCC unroll 8
        for (int k = 1; k < kFramesPerPass; ++k) products += AsDouble4(r[k])[v] * factor[k];
        column[v] += products;
      }
    }
    Double4* sums = AsDouble4(sum);
    for (int v = 0; v < vectors; ++v) {
      Double4 frames = AsDouble4(r[0])[v];
#pragma GCC unroll 8
      for (int k = 1; k < kFramesPerPass; ++k) frames += AsDouble4(r[k])[v];
      sums[v] += frames;
    }
  }
}

// window = (end_gram - start_gram) / n - mean mean^T, all d x d column-major with d a multiple
// of 4; `mean` is zero for uncentred features. The grams hold the upper triangle (UpperVectors),
// `window` gets both. Formed once per window and part, so worth the AVX2 clone as well.
__attribute__((target_clones("avx2", "default"))) void WindowMatrix(
    const double* __restrict end_gram, const double* __restrict start_gram,
    const double* __restrict mean, int d, double inverse_n, double* __restrict window) {
  using internal::AsDouble4;
  using internal::Double4;
  const Double4* means = AsDouble4(mean);
  for (int j = 0; j < d; ++j) {
    const std::ptrdiff_t column = static_cast<std::ptrdiff_t>(j) * d;
    const Double4* end = AsDouble4(end_gram + column);
    const Double4* start = AsDouble4(start_gram + column);
    Double4* out = AsDouble4(window + column);
    for (int v = 0; v < UpperVectors(j); ++v) {
      out[v] = (end[v] - start[v]) * inverse_n - means[v] * mean[j];
    }
  }
  // The blocks of column i above its diagonal block hold row i of the lower triangle; since
  // x_i x_j = x_j x_i exactly, the mirror equals what the lower triangle would have summed.
  for (int i = 0; i < d; ++i) {
    const Double4* column = AsDouble4(window + static_cast<std::ptrdiff_t>(i) * d);
    for (int v = 0; v + 1 < UpperVectors(i); ++v) {
      const Double4 block = column[v];  // rows 4v to 4v + 3
      double* lower = window + static_cast<std::ptrdiff_t>(v) * internal::kDouble4Lanes * d + i;
      lower[0] = block[0];
      lower[d] = block[1];
      lower[2 * d] = block[2];
      lower[3 * d] = block[3];
    }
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
  const Eigen::VectorXd zero_row = Eigen::VectorXd::Zero(d);
  internal::LargestEigenvalueSolver solver(d);

  int position = 0;
  auto advance_to = [&](int frame) {
    if (frame > position) {
      AddFrames(x.row(position).data(), frame - position, d, zero_row.data(), running.gram.data(),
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
      // A memmove: Eigen's assignment loop is SSE2 code here, several times the instructions.
      std::copy_n(running.gram.data(), running.gram.size(), snapshot.gram.data());
      snapshot.sum = running.sum;
      ++next_start;
    }
    advance_to(end);
    const RunningSums& start = ring[k % ring_size];
    const double inverse_n = 1.0 / geometry.window_frames;
    if (centered) mean = (running.sum - start.sum) * inverse_n;
    WindowMatrix(running.gram.data(), start.gram.data(), mean.data(), d, inverse_n,
                 window_matrix.data());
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
  if (config.version != kChannelValueFeatures && config.version != kJointRotationFeatures) {
    return absl::InvalidArgumentError(
        absl::StrCat("feature version ", config.version, " is not known (expected 1 or 2)"));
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
  MOTIONQ_ASSIGN_OR_RETURN(FeatureLayout layout, FeatureLayoutOf(skeleton, map));
  return ExtractFeatures(motion, layout, config);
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
