#include "client/download_file.h"

#include <fcntl.h>
#include <openssl/evp.h>
#include <openssl/sha.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <utility>

#include "absl/strings/str_cat.h"

namespace motionq::client {

struct DownloadFile::Digest {
  struct Free {
    void operator()(EVP_MD_CTX* context) const { EVP_MD_CTX_free(context); }
  };
  std::unique_ptr<EVP_MD_CTX, Free> context{EVP_MD_CTX_new()};
};

absl::StatusOr<DownloadFile> DownloadFile::Create(const std::string& path) {
  auto digest = std::make_unique<Digest>();
  if (digest->context == nullptr ||
      EVP_DigestInit_ex(digest->context.get(), EVP_sha256(), nullptr) != 1) {
    return absl::InternalError("cannot set up SHA-256");
  }
  const std::string partial = path + ".partial";
  const int fd = ::open(partial.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) return absl::ErrnoToStatus(errno, absl::StrCat("cannot write ", partial));
  return DownloadFile(path, fd, std::move(digest));
}

DownloadFile::DownloadFile(std::string path, int fd, std::unique_ptr<Digest> digest)
    : path_(std::move(path)),
      partial_path_(path_ + ".partial"),
      fd_(fd),
      digest_(std::move(digest)) {}

DownloadFile::DownloadFile(DownloadFile&& other) noexcept
    : path_(std::move(other.path_)),
      partial_path_(std::move(other.partial_path_)),
      fd_(std::exchange(other.fd_, -1)),
      size_(other.size_),
      digest_(std::move(other.digest_)) {}

DownloadFile::~DownloadFile() {
  if (fd_ < 0) return;
  ::close(fd_);
  ::unlink(partial_path_.c_str());
}

absl::Status DownloadFile::Append(absl::string_view bytes) {
  if (fd_ < 0) return absl::FailedPreconditionError("download already committed");
  EVP_DigestUpdate(digest_->context.get(), bytes.data(), bytes.size());
  while (!bytes.empty()) {
    const ssize_t written = ::write(fd_, bytes.data(), bytes.size());
    if (written < 0 && errno == EINTR) continue;
    if (written < 0)
      return absl::ErrnoToStatus(errno, absl::StrCat("cannot write ", partial_path_));
    bytes.remove_prefix(static_cast<std::size_t>(written));
    size_ += static_cast<std::uint64_t>(written);
  }
  return absl::OkStatus();
}

absl::Status DownloadFile::Commit(std::uint64_t expected_size, absl::string_view expected_sha256) {
  if (fd_ < 0) return absl::FailedPreconditionError("download already committed");
  unsigned char digest[SHA256_DIGEST_LENGTH];
  unsigned int length = 0;
  EVP_DigestFinal_ex(digest_->context.get(), digest, &length);
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  for (unsigned int i = 0; i < length; ++i) {
    hex.push_back(kHex[digest[i] >> 4]);
    hex.push_back(kHex[digest[i] & 0xf]);
  }
  if (size_ != expected_size) {
    return absl::DataLossError(absl::StrCat("received ", size_, " bytes for ", path_,
                                            ", the server announced ", expected_size));
  }
  if (hex != expected_sha256) {
    return absl::DataLossError(absl::StrCat("the bytes received for ", path_, " have SHA-256 ", hex,
                                            ", the server announced ", expected_sha256));
  }
  if (::fsync(fd_) != 0) {
    return absl::ErrnoToStatus(errno, absl::StrCat("cannot flush ", partial_path_));
  }
  if (::close(std::exchange(fd_, -1)) != 0) {
    const int error = errno;
    ::unlink(partial_path_.c_str());
    return absl::ErrnoToStatus(error, absl::StrCat("cannot write ", partial_path_));
  }
  if (std::rename(partial_path_.c_str(), path_.c_str()) != 0) {
    const int error = errno;
    ::unlink(partial_path_.c_str());
    return absl::ErrnoToStatus(error, absl::StrCat("cannot rename ", partial_path_, " to ", path_));
  }
  // The rename itself survives a crash once the folder is on disk.
  std::filesystem::path folder = std::filesystem::path(path_).parent_path();
  if (folder.empty()) folder = ".";
  const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
  return absl::OkStatus();
}

}  // namespace motionq::client
