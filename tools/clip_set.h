// Loads a list of clips (ASF skeletons once each, AMC clips over several threads) and extracts
// their window features, for the evaluation and training tools.
#ifndef MOTIONQ_TOOLS_CLIP_SET_H_
#define MOTIONQ_TOOLS_CLIP_SET_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/motion.h"
#include "core/symbol.h"
#include "core/window_features.h"
#include "tools/clip_list.h"

namespace motionq::tools {

struct LoadedClip {
  ListedClip listing;
  FeatureMatrix features;
  Motion motion;  // empty unless LoadOptions::keep_motion
  int frame_count = 0;
};

struct LoadOptions {
  FeatureConfig features;
  double fps = kDefaultFps;  // AMC files carry no rate
  bool keep_motion = false;
  int threads = 2;
};

// Fails on the first unreadable or malformed file, with its path in the message.
absl::StatusOr<std::vector<LoadedClip>> LoadClips(const std::string& folder,
                                                  const std::vector<ListedClip>& clips,
                                                  const LoadOptions& options);

}  // namespace motionq::tools

#endif  // MOTIONQ_TOOLS_CLIP_SET_H_
