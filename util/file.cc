#include "util/file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <vector>

#include "absl/strings/str_cat.h"

namespace motionq {
namespace {

// Owns a POSIX file descriptor.
class FileDescriptor {
 public:
  explicit FileDescriptor(int fd) : fd_(fd) {}
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  ~FileDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }
  // Closes now, so that the caller sees the error (a write may fail only at close).
  int Close() {
    const int result = ::close(fd_);
    fd_ = -1;
    return result;
  }

 private:
  int fd_;
};

absl::Status IoError(int error_number, const std::string& path, absl::string_view what) {
  return absl::ErrnoToStatus(error_number, absl::StrCat(path, ": cannot ", what));
}

}  // namespace

absl::Status ForEachFileChunk(const std::string& path,
                              const std::function<absl::Status(std::string_view)>& consume) {
  FileDescriptor file(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
  if (file.get() < 0) return IoError(errno, path, "open");
  std::vector<char> buffer(kFileChunkBytes);
  while (true) {
    ssize_t got = ::read(file.get(), buffer.data(), buffer.size());
    if (got < 0) {
      if (errno == EINTR) continue;
      return IoError(errno, path, "read");
    }
    if (got == 0) return absl::OkStatus();
    absl::Status status = consume(std::string_view(buffer.data(), static_cast<std::size_t>(got)));
    if (!status.ok()) return status;
  }
}

absl::StatusOr<std::string> ReadFile(const std::string& path, std::size_t max_bytes) {
  std::string contents;
  absl::Status status = ForEachFileChunk(path, [&](std::string_view chunk) {
    if (chunk.size() > max_bytes - contents.size()) {
      return absl::ResourceExhaustedError(
          absl::StrCat(path, ": file is larger than the limit of ", max_bytes, " bytes"));
    }
    contents.append(chunk);
    return absl::OkStatus();
  });
  if (!status.ok()) return status;
  return contents;
}

absl::Status WriteFile(const std::string& path, absl::string_view contents) {
  FileDescriptor file(::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666));
  if (file.get() < 0) return IoError(errno, path, "open for writing");
  while (!contents.empty()) {
    const ssize_t wrote = ::write(file.get(), contents.data(), contents.size());
    if (wrote < 0) {
      if (errno == EINTR) continue;
      return IoError(errno, path, "write");
    }
    contents.remove_prefix(static_cast<std::size_t>(wrote));
  }
  if (file.Close() != 0) return IoError(errno, path, "write");
  return absl::OkStatus();
}

}  // namespace motionq
