// What a clip is called and how it is labelled, the same in every layer: the database's clip
// metadata (storage/), the search index's entries (search/) and what an upload names (engine/).
// Value types; thread-compatible.
#ifndef MOTIONQ_CORE_CLIP_LABELS_H_
#define MOTIONQ_CORE_CLIP_LABELS_H_

#include <string>
#include <utility>
#include <vector>

namespace motionq {

// key=value annotations; keys are non-empty and unique per clip.
using Tags = std::vector<std::pair<std::string, std::string>>;

struct ClipLabels {
  std::string name;     // required
  std::string label;    // category, e.g. "walk"; may be empty
  std::string subject;  // may be empty
  Tags tags;
};

}  // namespace motionq

#endif  // MOTIONQ_CORE_CLIP_LABELS_H_
