// DownloadFile: a file written from a server stream (an export, a backup) and put in place only
// once it is complete and verified, so an interrupted or damaged download never replaces what
// was at the path. The bytes go to PATH.partial (mode 0600: they are patient data), with a
// running SHA-256; Commit checks size and digest against what the server announced, fsyncs the
// file, renames it over PATH and fsyncs the folder. Destroying an uncommitted DownloadFile
// removes PATH.partial.
//
// Errors carry the errno's code and the path (DATA_LOSS for a size or digest mismatch). Not
// thread-safe; movable.
#ifndef MOTIONQ_CLIENT_DOWNLOAD_FILE_H_
#define MOTIONQ_CLIENT_DOWNLOAD_FILE_H_

#include <cstdint>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace motionq::client {

class DownloadFile {
 public:
  static absl::StatusOr<DownloadFile> Create(const std::string& path);
  DownloadFile(DownloadFile&& other) noexcept;
  DownloadFile& operator=(DownloadFile&&) = delete;
  ~DownloadFile();

  absl::Status Append(absl::string_view bytes);
  std::uint64_t size() const { return size_; }
  // `expected_sha256` is lowercase hex.
  absl::Status Commit(std::uint64_t expected_size, absl::string_view expected_sha256);

 private:
  struct Digest;
  DownloadFile(std::string path, int fd, std::unique_ptr<Digest> digest);

  std::string path_;
  std::string partial_path_;
  int fd_ = -1;  // -1 once committed or moved from
  std::uint64_t size_ = 0;
  std::unique_ptr<Digest> digest_;
};

}  // namespace motionq::client

#endif  // MOTIONQ_CLIENT_DOWNLOAD_FILE_H_
