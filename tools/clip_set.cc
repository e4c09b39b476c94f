#include "tools/clip_set.h"

#include <map>

#include "absl/strings/str_cat.h"
#include "core/amc_reader.h"
#include "core/asf_reader.h"
#include "core/body_parts.h"
#include "core/feature_layout.h"
#include "util/parallel.h"
#include "util/status.h"

namespace motionq::tools {

absl::StatusOr<std::vector<LoadedClip>> LoadClips(const std::string& folder,
                                                  const std::vector<ListedClip>& clips,
                                                  const LoadOptions& options) {
  struct LoadedSkeleton {
    Skeleton skeleton;
    FeatureLayout layout;
  };
  std::map<std::string, LoadedSkeleton> skeletons;
  for (const ListedClip& clip : clips) {
    if (skeletons.contains(clip.skeleton)) continue;
    const std::string path = absl::StrCat(folder, "/", clip.skeleton);
    MOTIONQ_ASSIGN_OR_RETURN(Skeleton skeleton, ReadAsfFile(path));
    absl::StatusOr<FeatureLayout> layout = FeatureLayoutOf(skeleton);
    if (!layout.ok()) {
      return absl::InvalidArgumentError(absl::StrCat(path, ": ", layout.status().message()));
    }
    skeletons.emplace(clip.skeleton, LoadedSkeleton{std::move(skeleton), *std::move(layout)});
  }

  std::vector<LoadedClip> loaded(clips.size());
  std::vector<absl::Status> errors(clips.size());
  ParallelFor(clips.size(), options.threads, [&](std::size_t i) {
    const LoadedSkeleton& skeleton = skeletons.at(clips[i].skeleton);
    const std::string path = absl::StrCat(folder, "/", clips[i].clip);
    AmcReaderOptions reader_options;
    reader_options.fps = options.fps;
    absl::StatusOr<Motion> motion = ReadAmcFile(path, skeleton.skeleton, reader_options);
    if (!motion.ok()) {
      errors[i] = motion.status();
      return;
    }
    absl::StatusOr<FeatureMatrix> features =
        ExtractFeatures(*motion, skeleton.layout, options.features);
    if (!features.ok()) {
      errors[i] = absl::Status(features.status().code(),
                               absl::StrCat(path, ": ", features.status().message()));
      return;
    }
    loaded[i].listing = clips[i];
    loaded[i].features = *std::move(features);
    loaded[i].frame_count = motion->frame_count();
    if (options.keep_motion) loaded[i].motion = *std::move(motion);
  });
  for (const absl::Status& error : errors) MOTIONQ_RETURN_IF_ERROR(error);
  return loaded;
}

}  // namespace motionq::tools
