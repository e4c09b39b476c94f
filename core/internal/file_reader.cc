#include "core/internal/file_reader.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <vector>

#include "core/internal/text_scanner.h"

namespace motionq::internal {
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

 private:
  int fd_;
};

absl::Status IoError(int error_number, const std::string& path, std::string_view what) {
  return absl::ErrnoToStatus(error_number, StrCat(path, ": cannot ", what));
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

absl::StatusOr<std::string> ReadFileBounded(const std::string& path, std::size_t max_bytes) {
  std::string contents;
  absl::Status status = ForEachFileChunk(path, [&](std::string_view chunk) {
    if (chunk.size() > max_bytes - contents.size()) {
      return absl::ResourceExhaustedError(
          StrCat(path, ": file is larger than the limit of ", max_bytes, " bytes"));
    }
    contents.append(chunk);
    return absl::OkStatus();
  });
  if (!status.ok()) return status;
  return contents;
}

}  // namespace motionq::internal
