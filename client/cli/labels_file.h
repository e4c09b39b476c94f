// The labels file that upload-dir reads and export-dir writes: one line per clip file,
//
//   CLIP<TAB>LABEL[<TAB>SKELETON[<TAB>FPS[<TAB>SUBJECT[<TAB>KEY=VALUE]...]]]
//
// CLIP is the AMC file's name in the folder, SKELETON an ASF file name relative to it, FPS the
// clip's frame rate, SUBJECT its subject and every further field one tag. An empty SKELETON or
// FPS means upload-dir's default for it; SUBJECT, when the line has the field, is taken as is
// (even empty). Blank lines and lines starting with '#' are skipped; CRLF line ends are read.
// A field cannot hold a tab or a line break, nor a tag key an '=', so a clip whose metadata
// does is refused by FormatLabelsLine rather than written wrongly.
//
// Errors name the file and line (INVALID_ARGUMENT) or carry the errno's code. Pure functions
// and value types; thread-safe.
#ifndef MOTIONQ_CLIENT_CLI_LABELS_FILE_H_
#define MOTIONQ_CLIENT_CLI_LABELS_FILE_H_

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"

namespace motionq::cli {

struct LabelEntry {
  std::string label;
  std::string skeleton;                // empty: the default skeleton rule
  std::optional<double> fps;           // none: --fps
  std::optional<std::string> subject;  // none: the file name's NN
  std::vector<std::pair<std::string, std::string>> tags;
};

// Entries by CLIP.
absl::StatusOr<std::map<std::string, LabelEntry>> ReadLabelsFile(const std::string& path);

// The line for `clip` (with its line end).
absl::StatusOr<std::string> FormatLabelsLine(const std::string& clip, const LabelEntry& entry);

}  // namespace motionq::cli

#endif  // MOTIONQ_CLIENT_CLI_LABELS_FILE_H_
