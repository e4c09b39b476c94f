// RawAmcReader: a stored clip's original AMC bytes, expanded a piece at a time from the
// compressed copy that MotionStore::OpenRawAmc read out of the database. The caller can pass a
// clip on (an export, a file) without holding the text whole: the reader holds only the
// compressed copy (about a third of the text's size) and no database connection or
// transaction, so a slow consumer delays nobody else.
//
// Errors: DATA_LOSS when the stored copy is damaged or does not expand to its recorded size,
// found when reading reaches the damage (the bytes returned before it are the stored ones).
// Sticky. Not thread-safe; movable.
#ifndef MOTIONQ_STORAGE_RAW_AMC_READER_H_
#define MOTIONQ_STORAGE_RAW_AMC_READER_H_

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "absl/status/statusor.h"

namespace motionq::storage {

namespace internal {
class Decompressor;
}  // namespace internal

class RawAmcReader {
 public:
  RawAmcReader(RawAmcReader&&) noexcept;
  RawAmcReader& operator=(RawAmcReader&&) noexcept;
  ~RawAmcReader();

  // Bytes in total.
  std::int64_t size() const { return size_; }
  // Lowercase hex SHA-256 of the bytes: the clip's content hash, recorded when it was stored.
  const std::string& content_hash() const { return content_hash_; }

  // Writes up to `capacity` (> 0) of the next bytes to `out` and returns how many: fewer than
  // `capacity` only for the last piece, 0 at the end.
  absl::StatusOr<std::size_t> Read(char* out, std::size_t capacity);
  // All the bytes, read from the start (call it instead of Read). INTERNAL when fewer than
  // size() come; errors as Read's (DATA_LOSS for a damaged copy).
  absl::StatusOr<std::string> ReadAll();

 private:
  friend class MotionStore;
  RawAmcReader(std::unique_ptr<internal::Decompressor> decompressor, std::int64_t size,
               std::string content_hash);

  std::unique_ptr<internal::Decompressor> decompressor_;
  std::int64_t size_ = 0;
  std::string content_hash_;
};

}  // namespace motionq::storage

#endif  // MOTIONQ_STORAGE_RAW_AMC_READER_H_
