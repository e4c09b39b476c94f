#include "tools/motion_corpus.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "absl/strings/str_cat.h"
#include "tools/clip_list.h"
#include "tools/clip_set.h"
#include "util/status.h"

namespace motionq::tools {
namespace {

// Rows of `features` at fractional positions, linearly interpolated.
FeatureMatrix Resample(const FeatureMatrix& features, const std::vector<double>& positions) {
  const Eigen::Index last = features.rows() - 1;
  FeatureMatrix out(static_cast<Eigen::Index>(positions.size()), 3);
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const double x = std::clamp(positions[i], 0.0, static_cast<double>(last));
    const Eigen::Index below = std::min<Eigen::Index>(static_cast<Eigen::Index>(x), last);
    const Eigen::Index above = std::min<Eigen::Index>(below + 1, last);
    const double t = x - static_cast<double>(below);
    out.row(static_cast<Eigen::Index>(i)) = (1 - t) * features.row(below) + t * features.row(above);
  }
  return out;
}

}  // namespace

MotionCorpus::MotionCorpus(std::vector<FeatureMatrix> sources, std::uint64_t seed)
    : sources_(std::move(sources)), random_(seed) {}

FeatureMatrix MotionCorpus::SubRange(const FeatureMatrix& features, double min_fraction,
                                     double max_fraction) {
  const Eigen::Index rows = features.rows();
  const double fraction =
      std::uniform_real_distribution<double>(min_fraction, max_fraction)(random_);
  const Eigen::Index length =
      std::clamp<Eigen::Index>(static_cast<Eigen::Index>(std::lround(fraction * rows)), 1, rows);
  const Eigen::Index start = std::uniform_int_distribution<Eigen::Index>(0, rows - length)(random_);
  return features.middleRows(start, length);
}

FeatureMatrix MotionCorpus::Alter(const FeatureMatrix& features) {
  const double factor =
      std::exp(std::uniform_real_distribution<double>(std::log(0.8), std::log(1.25))(random_));
  const double phase = std::uniform_real_distribution<double>(0, 2 * std::numbers::pi)(random_);
  const Eigen::Index rows = features.rows();
  const int length = std::max(1, static_cast<int>(std::lround(rows * factor)));
  // Output row i shows the source at i / factor, give or take 5% of the local rate.
  std::vector<double> positions(length);
  double x = 0;
  for (int i = 0; i < length; ++i) {
    positions[i] = x;
    x += (1 + 0.05 * std::sin(phase + 2 * std::numbers::pi * i / std::max(8.0, length / 2.0))) /
         factor;
  }
  // The warped clip spans the whole piece.
  const double span = positions.back();
  for (double& position : positions) position = span > 0 ? position * (rows - 1) / span : 0;
  FeatureMatrix warped = Resample(features, positions);
  std::normal_distribution<double> noise(0.0, 0.05);
  for (Eigen::Index i = 0; i < warped.size(); ++i) warped.data()[i] *= std::exp(noise(random_));
  return warped;
}

CorpusClip MotionCorpus::Next() {
  std::uniform_int_distribution<std::size_t> pick(0, sources_.size() - 1);
  CorpusClip clip;
  clip.name = absl::StrCat("synthetic-", ++made_);
  clip.source = static_cast<int>(pick(random_));
  const double kind = std::uniform_real_distribution<double>(0, 1)(random_);
  FeatureMatrix base;
  if (kind < 0.40) {
    base = sources_[clip.source];
  } else if (kind < 0.75) {
    base = SubRange(sources_[clip.source], 0.3, 1.0);
  } else {
    const int pieces = std::uniform_int_distribution<int>(2, 3)(random_);
    std::vector<FeatureMatrix> parts;
    Eigen::Index rows = 0;
    for (int p = 0; p < pieces; ++p) {
      const std::size_t source = p == 0 ? static_cast<std::size_t>(clip.source) : pick(random_);
      parts.push_back(SubRange(sources_[source], 0.3, 0.7));
      rows += parts.back().rows();
    }
    base.resize(rows, 3);
    rows = 0;
    for (const FeatureMatrix& part : parts) {
      base.middleRows(rows, part.rows()) = part;
      rows += part.rows();
    }
  }
  clip.features = Alter(base);
  return clip;
}

Motion AlteredRecording(const Motion& motion, const Skeleton& skeleton, int step,
                        double noise_degrees, std::mt19937_64& random) {
  Motion altered;
  altered.fps = motion.fps / step;
  altered.angle_unit = motion.angle_unit;
  altered.channel_count = motion.channel_count;
  const double scale = motion.angle_unit == AngleUnit::kDegrees ? 1.0 : std::numbers::pi / 180;
  std::normal_distribution<double> noise(0.0, noise_degrees * scale);
  const int channels = motion.channel_count;
  for (int frame = 0; frame < motion.frame_count(); frame += step) {
    for (int c = 0; c < channels; ++c) {
      const Dof dof = skeleton.channels[c].dof;
      const bool rotation = dof == Dof::kRx || dof == Dof::kRy || dof == Dof::kRz;
      altered.values.push_back(motion.values[frame * channels + c] +
                               (rotation ? noise(random) : 0.0));
    }
  }
  return altered;
}

absl::StatusOr<std::vector<FeatureMatrix>> LoadSourceFeatures(const std::string& folder,
                                                              const std::string& fallback_skeleton,
                                                              const FeatureConfig& features) {
  MOTIONQ_ASSIGN_OR_RETURN(const std::vector<ListedClip> listed,
                           ListAmcFolder(folder, fallback_skeleton));
  LoadOptions load;
  load.features = features;
  MOTIONQ_ASSIGN_OR_RETURN(std::vector<LoadedClip> loaded, LoadClips(folder, listed, load));
  std::vector<FeatureMatrix> sources;
  for (LoadedClip& clip : loaded) sources.push_back(std::move(clip.features));
  return sources;
}

}  // namespace motionq::tools
