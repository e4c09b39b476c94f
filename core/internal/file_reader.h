// Reading files for the text readers: whole (bounded) or streamed in fixed-size chunks.
//
// Errors: NOT_FOUND for a missing file, RESOURCE_EXHAUSTED when the file exceeds the byte cap,
// and the errno-derived status for other I/O failures; messages name the path.
#ifndef MOTIONQ_CORE_INTERNAL_FILE_READER_H_
#define MOTIONQ_CORE_INTERNAL_FILE_READER_H_

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace motionq::internal {

inline constexpr std::size_t kFileChunkBytes = std::size_t{1} << 16;

// Calls `consume` with successive chunks of the file (each at most kFileChunkBytes) until the
// end of the file or until `consume` returns an error, which is then returned. Holds one chunk
// in memory at a time.
absl::Status ForEachFileChunk(const std::string& path,
                              const std::function<absl::Status(std::string_view)>& consume);

// The whole file, refused with RESOURCE_EXHAUSTED if it is longer than `max_bytes`.
absl::StatusOr<std::string> ReadFileBounded(const std::string& path, std::size_t max_bytes);

}  // namespace motionq::internal

#endif  // MOTIONQ_CORE_INTERNAL_FILE_READER_H_
