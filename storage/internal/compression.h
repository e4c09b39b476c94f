// Decompression of the raw AMC bytes MotionStore retains. New rows are zstd frames (written by
// storage/raw_amc_encoder.h; on CMU AMC text at level 1: 3.2x smaller, about 5x faster than zlib
// level 1); rows written before schema version 3 are zlib streams and stay readable.
#ifndef MOTIONQ_STORAGE_INTERNAL_COMPRESSION_H_
#define MOTIONQ_STORAGE_INTERNAL_COMPRESSION_H_

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace motionq::storage::internal {

enum class RawCodec { kZlib, kZstd };

// The name the database records in clip_raw_amc.codec: "zlib" or "zstd".
std::string_view RawCodecName(RawCodec codec);
// DATA_LOSS for a name this binary does not know (a corrupt or foreign row).
absl::StatusOr<RawCodec> ParseRawCodec(std::string_view name);

// Expands one compressed stream a piece at a time into the caller's buffer, so a large clip
// can be passed on without ever being held whole. The stream must give exactly `expected_size`
// bytes and end there: DATA_LOSS if it is damaged, truncated, longer than recorded or followed
// by trailing bytes (found when reading reaches the point, so earlier pieces were good).
// Not thread-safe; movable. Errors are sticky.
class Decompressor {
 public:
  // Keeps `compressed` for its lifetime. INTERNAL when the codec cannot be set up.
  static absl::StatusOr<Decompressor> Create(RawCodec codec, std::string compressed,
                                             std::size_t expected_size);
  Decompressor(Decompressor&&) noexcept;
  Decompressor& operator=(Decompressor&&) noexcept;
  ~Decompressor();

  std::size_t expected_size() const;
  // Writes up to `capacity` (> 0) bytes of the output to `out` and returns how many: fewer than
  // `capacity` only at the end, 0 once everything was returned. The stream's end is checked by
  // the read that returns its last byte (or by the first read of an empty output).
  absl::StatusOr<std::size_t> Read(char* out, std::size_t capacity);

 private:
  class Stream;
  explicit Decompressor(std::unique_ptr<Stream> stream);
  std::unique_ptr<Stream> stream_;
};

// The whole output at once: Create, then one Read of `expected_size` bytes. Never allocates
// more than `expected_size` bytes for the output.
absl::StatusOr<std::string> Decompress(RawCodec codec, std::string_view compressed,
                                       std::size_t expected_size);

}  // namespace motionq::storage::internal

#endif  // MOTIONQ_STORAGE_INTERNAL_COMPRESSION_H_
