#include "core/codebook_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "absl/strings/str_cat.h"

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
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int error = errno;
    const std::string message =
        absl::StrCat(path, ": cannot open codebook: ", std::strerror(error));
    return error == ENOENT ? absl::NotFoundError(message) : absl::PermissionDeniedError(message);
  }
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) return absl::DataLossError(absl::StrCat(path, ": read error"));
  absl::StatusOr<Codebook> codebook = CodebookFromBytes(bytes.str());
  if (!codebook.ok()) {
    return absl::Status(codebook.status().code(),
                        absl::StrCat(path, ": ", codebook.status().message()));
  }
  return codebook;
}

absl::Status WriteCodebookFile(const std::string& path, const Codebook& codebook) {
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) {
      return absl::PermissionDeniedError(
          absl::StrCat(temporary, ": cannot create: ", std::strerror(errno)));
    }
    out << CodebookToBytes(codebook);
    out.flush();
    if (!out) {
      std::remove(temporary.c_str());
      return absl::DataLossError(absl::StrCat(temporary, ": write failed"));
    }
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const int error = errno;
    std::remove(temporary.c_str());
    return absl::PermissionDeniedError(
        absl::StrCat(path, ": cannot replace: ", std::strerror(error)));
  }
  return absl::OkStatus();
}

}  // namespace motionq
