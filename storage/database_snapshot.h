// DatabaseSnapshot: a consistent copy of a motion database taken while the database keeps
// serving, to be read out once, in pieces (an online backup streamed to a client).
//
// MotionStore::Snapshot makes it with SQLite's online backup API inside one read transaction:
// the copy holds exactly the commits made before the snapshot began, whatever is written
// meanwhile, and writers are never blocked (WAL). The copy is a temporary file beside the
// database, so the disk needs room for it; it is unlinked as soon as it is complete and open,
// so it disappears with this object (or the process) and leaves no stray copy of patient data.
// The copy is a complete motion database: `motionq-server --db COPY` serves it.
//
// Errors: INTERNAL for an I/O error while reading the copy (sticky). Not thread-safe.
#ifndef MOTIONQ_STORAGE_DATABASE_SNAPSHOT_H_
#define MOTIONQ_STORAGE_DATABASE_SNAPSHOT_H_

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "storage/motion_store.h"

namespace motionq::storage {

namespace internal {
class Sha256Digest;
}  // namespace internal

class DatabaseSnapshot {
 public:
  // Takes ownership of `fd`, an open descriptor of the (unlinked) copy.
  DatabaseSnapshot(int fd, std::int64_t size_bytes, StoreStats stats);
  ~DatabaseSnapshot();
  DatabaseSnapshot(const DatabaseSnapshot&) = delete;
  DatabaseSnapshot& operator=(const DatabaseSnapshot&) = delete;

  // Size of the copy in bytes.
  std::int64_t size_bytes() const { return size_bytes_; }
  // What the copy holds, read in the snapshot's own transaction.
  const StoreStats& stats() const { return stats_; }

  // Writes up to `capacity` (> 0) of the next bytes to `out` and returns how many; 0 at the end.
  absl::StatusOr<std::size_t> Read(char* out, std::size_t capacity);
  // Lowercase hex SHA-256 of every byte Read returned. Call once, after the end.
  absl::StatusOr<std::string> FinishSha256();

 private:
  int fd_;
  std::int64_t size_bytes_;
  StoreStats stats_;
  std::unique_ptr<internal::Sha256Digest> digest_;
  absl::Status error_;
};

}  // namespace motionq::storage

#endif  // MOTIONQ_STORAGE_DATABASE_SNAPSHOT_H_
