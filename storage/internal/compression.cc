#include "storage/internal/compression.h"

#include <zlib.h>

#include "absl/strings/str_cat.h"

namespace motionq::storage::internal {

absl::StatusOr<std::string> ZlibCompress(std::string_view bytes, int level) {
  if (level < 1 || level > 9) {
    return absl::InvalidArgumentError(absl::StrCat("zlib level ", level, " is not in 1..9"));
  }
  uLongf size = compressBound(static_cast<uLong>(bytes.size()));
  std::string out(size, '\0');
  int code = compress2(reinterpret_cast<Bytef*>(out.data()), &size,
                       reinterpret_cast<const Bytef*>(bytes.data()),
                       static_cast<uLong>(bytes.size()), level);
  if (code != Z_OK) {
    return absl::InternalError(absl::StrCat("zlib compress2 failed with code ", code));
  }
  out.resize(size);
  return out;
}

absl::StatusOr<std::string> ZlibDecompress(std::string_view compressed, std::size_t expected_size) {
  std::string out(expected_size, '\0');
  uLongf size = static_cast<uLongf>(expected_size);
  // A one-byte scratch keeps the destination pointer valid when the expected size is 0.
  Bytef scratch = 0;
  int code = uncompress(expected_size == 0 ? &scratch : reinterpret_cast<Bytef*>(out.data()), &size,
                        reinterpret_cast<const Bytef*>(compressed.data()),
                        static_cast<uLong>(compressed.size()));
  if (code != Z_OK || size != expected_size) {
    return absl::DataLossError(absl::StrCat("stored raw AMC does not inflate to its recorded ",
                                            expected_size, " bytes (zlib code ", code, ")"));
  }
  return out;
}

}  // namespace motionq::storage::internal
