// Decompression of the raw AMC bytes MotionStore retains. New rows are zstd frames (written by
// storage/raw_amc_encoder.h; on CMU AMC text at level 1: 3.2x smaller, about 5x faster than zlib
// level 1); rows written before schema version 3 are zlib streams and stay readable.
#ifndef MOTIONQ_STORAGE_INTERNAL_COMPRESSION_H_
#define MOTIONQ_STORAGE_INTERNAL_COMPRESSION_H_

#include <cstddef>
#include <string>
#include <string_view>

#include "absl/status/statusor.h"

namespace motionq::storage::internal {

enum class RawCodec { kZlib, kZstd };

// The name the database records in clip_raw_amc.codec: "zlib" or "zstd".
std::string_view RawCodecName(RawCodec codec);
// DATA_LOSS for a name this binary does not know (a corrupt or foreign row).
absl::StatusOr<RawCodec> ParseRawCodec(std::string_view name);

// Expands `compressed`, which must give exactly `expected_size` bytes: DATA_LOSS if it does not
// (damaged, truncated or trailing bytes). Never allocates more than `expected_size` bytes.
absl::StatusOr<std::string> Decompress(RawCodec codec, std::string_view compressed,
                                       std::size_t expected_size);

}  // namespace motionq::storage::internal

#endif  // MOTIONQ_STORAGE_INTERNAL_COMPRESSION_H_
