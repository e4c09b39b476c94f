#include "core/codebook_file.h"

#include <cerrno>
#include <cstdio>
#include <limits>

#include "absl/strings/str_cat.h"
#include "util/file.h"

namespace motionq {

absl::StatusOr<Codebook> CodebookFromBytes(std::string_view bytes) {
  v1::Codebook proto;
  if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()) ||
      !proto.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) {
    return absl::InvalidArgumentError(
        absl::StrCat("invalid codebook: ", bytes.size(), " bytes are not a motionq.v1.Codebook"));
  }
  return Codebook::FromProto(proto);
}

std::string CodebookToBytes(const Codebook& codebook) {
  return codebook.ToProto().SerializeAsString();
}

absl::StatusOr<Codebook> ReadCodebookFile(const std::string& path) {
  absl::StatusOr<std::string> bytes = ReadFile(path);
  if (!bytes.ok()) {
    return absl::Status(bytes.status().code(), absl::StrCat("codebook ", bytes.status().message()));
  }
  absl::StatusOr<Codebook> codebook = CodebookFromBytes(*bytes);
  if (!codebook.ok()) {
    return absl::Status(codebook.status().code(),
                        absl::StrCat(path, ": ", codebook.status().message()));
  }
  return codebook;
}

absl::Status WriteCodebookFile(const std::string& path, const Codebook& codebook) {
  // Written beside and renamed over, so that a reader never sees half a codebook.
  const std::string temporary = path + ".tmp";
  if (absl::Status written = WriteFile(temporary, CodebookToBytes(codebook)); !written.ok()) {
    std::remove(temporary.c_str());
    return written;
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const int error = errno;
    std::remove(temporary.c_str());
    return absl::ErrnoToStatus(error, absl::StrCat(path, ": cannot replace"));
  }
  return absl::OkStatus();
}

}  // namespace motionq
