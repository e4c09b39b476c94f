// Reads an Acclaim skeleton file (ASF) into a Skeleton.
//
// Understood: :version, :name, :units (mass, length, angle deg|rad), :documentation, :root
// (order, axis, position, orientation), :bonedata (begin/end blocks with id, name, direction,
// length, axis, dof, limits; bodymass and cofmass are accepted and ignored), :hierarchy
// (begin/end; "parent child child ..."), and :skin (ignored). '#' starts a comment; blank lines,
// CRLF or LF line ends, commas and parentheses as separators are all accepted; keywords and bone
// names are case-insensitive. Limits may span several lines and may use inf/-inf.
//
// The channel layout is the root's dofs in `order` order, then each bone's dofs in :bonedata
// order (bones without dofs contribute none).
//
// Errors: INVALID_ARGUMENT for malformed content, with "<source>:<line>: what was expected";
// RESOURCE_EXHAUSTED when the text exceeds max_bytes, a line exceeds max_line_length or there
// are more than max_bones bones; NOT_FOUND (from ReadAsfFile) for a missing file. On error no
// partial skeleton is returned. Stateless and thread-safe.
#ifndef MOTIONQ_CORE_ASF_READER_H_
#define MOTIONQ_CORE_ASF_READER_H_

#include <cstddef>
#include <string>
#include <string_view>

#include "absl/status/statusor.h"
#include "core/skeleton.h"

namespace motionq {

struct AsfReaderOptions {
  std::string source_name = "<asf>";  // used in error messages: "<source>:<line>: ..."
  std::size_t max_bytes = 1 << 20;
  std::size_t max_line_length = 4096;
  int max_bones = 256;
};

absl::StatusOr<Skeleton> ParseAsf(std::string_view text, const AsfReaderOptions& options = {});

// Reads and parses the file at `path`. An empty options.source_name or the default "<asf>"
// is replaced by `path`.
absl::StatusOr<Skeleton> ReadAsfFile(const std::string& path, AsfReaderOptions options = {});

}  // namespace motionq

#endif  // MOTIONQ_CORE_ASF_READER_H_
