#include "tools/clip_set.h"

#include <atomic>
#include <map>
#include <thread>

#include "absl/strings/str_cat.h"
#include "core/amc_reader.h"
#include "core/asf_reader.h"
#include "core/body_parts.h"
#include "core/status.h"

namespace motionq::tools {

absl::StatusOr<std::vector<LoadedClip>> LoadClips(const std::string& folder,
                                                  const std::vector<ListedClip>& clips,
                                                  const LoadOptions& options) {
  struct LoadedSkeleton {
    Skeleton skeleton;
    BodyPartChannels parts;
  };
  std::map<std::string, LoadedSkeleton> skeletons;
  for (const ListedClip& clip : clips) {
    if (skeletons.contains(clip.skeleton)) continue;
    const std::string path = absl::StrCat(folder, "/", clip.skeleton);
    MOTIONQ_ASSIGN_OR_RETURN(Skeleton skeleton, ReadAsfFile(path));
    absl::StatusOr<BodyPartChannels> parts = ResolveBodyParts(skeleton, CmuBodyPartMap());
    if (!parts.ok()) {
      return absl::InvalidArgumentError(absl::StrCat(path, ": ", parts.status().message()));
    }
    skeletons.emplace(clip.skeleton, LoadedSkeleton{std::move(skeleton), *std::move(parts)});
  }

  std::vector<LoadedClip> loaded(clips.size());
  std::vector<absl::Status> errors(clips.size());
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (size_t i = next++; i < clips.size(); i = next++) {
      const LoadedSkeleton& skeleton = skeletons.at(clips[i].skeleton);
      const std::string path = absl::StrCat(folder, "/", clips[i].clip);
      AmcReaderOptions reader_options;
      reader_options.fps = options.fps;
      absl::StatusOr<Motion> motion = ReadAmcFile(path, skeleton.skeleton, reader_options);
      if (!motion.ok()) {
        errors[i] = motion.status();
        continue;
      }
      absl::StatusOr<FeatureMatrix> features =
          ExtractFeatures(*motion, skeleton.parts, options.features);
      if (!features.ok()) {
        errors[i] = absl::Status(features.status().code(),
                                 absl::StrCat(path, ": ", features.status().message()));
        continue;
      }
      loaded[i].listing = clips[i];
      loaded[i].features = *std::move(features);
      loaded[i].frame_count = motion->frame_count();
      if (options.keep_motion) loaded[i].motion = *std::move(motion);
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < std::max(1, options.threads); ++t) threads.emplace_back(work);
  work();
  for (std::thread& thread : threads) thread.join();
  for (const absl::Status& error : errors) MOTIONQ_RETURN_IF_ERROR(error);
  return loaded;
}

}  // namespace motionq::tools
