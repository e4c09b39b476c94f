// Clip lists for the evaluation and training tools: tab-separated `clip<TAB>category<TAB>skeleton`
// lines (the format of labels/dev.tsv), '#' comments and blank lines ignored, CRLF accepted.
// A training list may leave out the category: `clip<TAB>skeleton`.
//
// Errors: NotFound for a missing file, InvalidArgument "<path>:<line>: ..." for a malformed line.
#ifndef MOTIONQ_TOOLS_CLIP_LIST_H_
#define MOTIONQ_TOOLS_CLIP_LIST_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace motionq::tools {

struct ListedClip {
  std::string clip;      // file name inside the data folder
  std::string category;  // empty when the list has none
  std::string skeleton;  // ASF file name inside the data folder
};

// require_category: every line must have the three columns.
absl::StatusOr<std::vector<ListedClip>> ReadClipList(const std::string& path,
                                                     bool require_category);

// Every *.amc in `folder` (sorted by name), each with the skeleton named by the clip's prefix
// before the first '_' (CMU style, "01_02.amc" -> "01.asf"); when that ASF is missing,
// `fallback_skeleton` if non-empty, else NotFound naming the clip.
absl::StatusOr<std::vector<ListedClip>> ListAmcFolder(const std::string& folder,
                                                      const std::string& fallback_skeleton);

}  // namespace motionq::tools

#endif  // MOTIONQ_TOOLS_CLIP_LIST_H_
