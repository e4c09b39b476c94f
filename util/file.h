// Whole files in and out, and files read in chunks; every binary and library reads and writes
// files through these.
//
// Errors name the path: NOT_FOUND for a missing file, PERMISSION_DENIED for one that may not be
// opened, RESOURCE_EXHAUSTED for one longer than the caller's bound, and the errno-derived status
// for other I/O failures. Thread-safe (no shared state).
#ifndef MOTIONQ_UTIL_FILE_H_
#define MOTIONQ_UTIL_FILE_H_

#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace motionq {

inline constexpr std::size_t kFileChunkBytes = std::size_t{1} << 16;

// Calls `consume` with successive chunks of the file (each at most kFileChunkBytes) until the
// end of the file or until `consume` returns an error, which is then returned. Holds one chunk
// in memory at a time.
absl::Status ForEachFileChunk(const std::string& path,
                              const std::function<absl::Status(std::string_view)>& consume);

// The whole file, refused with RESOURCE_EXHAUSTED if it is longer than `max_bytes`.
absl::StatusOr<std::string> ReadFile(
    const std::string& path, std::size_t max_bytes = std::numeric_limits<std::size_t>::max());

// Replaces the file's contents with `contents` (creating it with mode 0666 & ~umask).
absl::Status WriteFile(const std::string& path, absl::string_view contents);

}  // namespace motionq

#endif  // MOTIONQ_UTIL_FILE_H_
