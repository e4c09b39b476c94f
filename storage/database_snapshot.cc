#include "storage/database_snapshot.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string_view>
#include <utility>

#include "absl/strings/str_cat.h"
#include "storage/internal/content_hash.h"

namespace motionq::storage {

DatabaseSnapshot::DatabaseSnapshot(int fd, std::int64_t size_bytes, StoreStats stats)
    : fd_(fd),
      size_bytes_(size_bytes),
      stats_(std::move(stats)),
      digest_(std::make_unique<internal::Sha256Digest>()) {}

DatabaseSnapshot::~DatabaseSnapshot() { ::close(fd_); }

absl::StatusOr<std::size_t> DatabaseSnapshot::Read(char* out, std::size_t capacity) {
  if (!error_.ok()) return error_;
  std::size_t got = 0;
  while (got < capacity) {
    const ssize_t n = ::read(fd_, out + got, capacity - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      error_ = absl::InternalError(
          absl::StrCat("reading the database snapshot: ", std::strerror(errno)));
      return error_;
    }
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  digest_->Update(std::string_view(out, got));
  return got;
}

absl::StatusOr<std::string> DatabaseSnapshot::FinishSha256() { return digest_->FinishHex(); }

}  // namespace motionq::storage
