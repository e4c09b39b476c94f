// zlib compression of the raw AMC bytes MotionStore retains.
#ifndef MOTIONQ_STORAGE_INTERNAL_COMPRESSION_H_
#define MOTIONQ_STORAGE_INTERNAL_COMPRESSION_H_

#include <cstddef>
#include <string>
#include <string_view>

#include "absl/status/statusor.h"

namespace motionq::storage::internal {

// zlib stream (RFC 1950) of `bytes` at `level` 1..9; INVALID_ARGUMENT for another level.
absl::StatusOr<std::string> ZlibCompress(std::string_view bytes, int level);
// Inflates `compressed`, which must expand to exactly `expected_size` bytes (DATA_LOSS if not).
absl::StatusOr<std::string> ZlibDecompress(std::string_view compressed, std::size_t expected_size);

}  // namespace motionq::storage::internal

#endif  // MOTIONQ_STORAGE_INTERNAL_COMPRESSION_H_
