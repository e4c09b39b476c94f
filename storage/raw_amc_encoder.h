// RawAmcEncoder: turns an upload's AMC bytes, fed chunk by chunk as they arrive, into the form
// MotionStore keeps of them (EncodedAmc): the SHA-256 content hash that identifies the upload
// and, when asked to, one zstd frame of the bytes (level 1 by default, with a content checksum).
// Encoding while the upload streams in means the caller never holds the whole text, and the
// work can overlap receiving and parsing.
//
// Not thread-safe: one encoder per upload, used by one thread at a time (it may be handed to
// another thread between calls). Errors (INTERNAL from zstd or OpenSSL) are sticky.
#ifndef MOTIONQ_STORAGE_RAW_AMC_ENCODER_H_
#define MOTIONQ_STORAGE_RAW_AMC_ENCODER_H_

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace motionq::storage {

struct EncodedAmc {
  std::string content_hash;  // lowercase hex SHA-256 of the bytes
  std::int64_t size = 0;     // bytes before compression
  bool compressed = false;   // whether `zstd` holds the bytes
  std::string zstd;          // one zstd frame of the bytes when `compressed`
};

inline constexpr int kMinZstdLevel = 1;
inline constexpr int kMaxZstdLevel = 19;

class RawAmcEncoder {
 public:
  // `compress` = false only hashes (for a store that does not retain raw AMC). INVALID_ARGUMENT
  // for a level outside kMinZstdLevel..kMaxZstdLevel.
  static absl::StatusOr<RawAmcEncoder> Create(bool compress, int zstd_level = kMinZstdLevel);

  RawAmcEncoder(RawAmcEncoder&&) noexcept;
  RawAmcEncoder& operator=(RawAmcEncoder&&) noexcept;
  ~RawAmcEncoder();

  absl::Status Append(std::string_view bytes);
  // The encoding of everything appended. Call once; the encoder is spent afterwards.
  absl::StatusOr<EncodedAmc> Finish();

 private:
  struct State;
  explicit RawAmcEncoder(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

// The one-shot form: Create, Append(bytes), Finish.
absl::StatusOr<EncodedAmc> EncodeAmc(std::string_view bytes, bool compress,
                                     int zstd_level = kMinZstdLevel);

}  // namespace motionq::storage

#endif  // MOTIONQ_STORAGE_RAW_AMC_ENCODER_H_
