// Reading and writing codebooks as serialized motionq.v1.Codebook messages.
//
// Bytes are never trusted: parsing checks the format version, the feature config, the
// normalisation (3 finite offsets, 3 finite positive scales), exactly 8 components with 3 finite
// means each, finite non-negative weights summing to 1, 3 finite positive variances and labels
// forming a permutation of the 8 symbols; any violation is an InvalidArgument naming it.
// File errors carry the path (NotFound, PermissionDenied-like codes map to the errno).
#ifndef MOTIONQ_CORE_CODEBOOK_FILE_H_
#define MOTIONQ_CORE_CODEBOOK_FILE_H_

#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/codebook.h"

namespace motionq {

inline constexpr int kCodebookFormatVersion = 1;

absl::StatusOr<Codebook> CodebookFromBytes(std::string_view bytes);
std::string CodebookToBytes(const Codebook& codebook);

absl::StatusOr<Codebook> ReadCodebookFile(const std::string& path);
// Writes to a temporary file beside `path` and renames it over `path`, so a reader never sees
// a half-written codebook.
absl::Status WriteCodebookFile(const std::string& path, const Codebook& codebook);

}  // namespace motionq

#endif  // MOTIONQ_CORE_CODEBOOK_FILE_H_
