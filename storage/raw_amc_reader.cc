#include "storage/raw_amc_reader.h"

#include <string>
#include <utility>

#include "storage/internal/compression.h"
#include "util/status.h"

namespace motionq::storage {

RawAmcReader::RawAmcReader(std::unique_ptr<internal::Decompressor> decompressor, std::int64_t size,
                           std::string content_hash)
    : decompressor_(std::move(decompressor)), size_(size), content_hash_(std::move(content_hash)) {}
RawAmcReader::RawAmcReader(RawAmcReader&&) noexcept = default;
RawAmcReader& RawAmcReader::operator=(RawAmcReader&&) noexcept = default;
RawAmcReader::~RawAmcReader() = default;

absl::StatusOr<std::size_t> RawAmcReader::Read(char* out, std::size_t capacity) {
  return decompressor_->Read(out, capacity);
}

absl::StatusOr<std::string> RawAmcReader::ReadAll() {
  std::string bytes(static_cast<std::size_t>(size_), '\0');
  std::size_t got = 0;
  while (got < bytes.size()) {
    MOTIONQ_ASSIGN_OR_RETURN(const std::size_t n, Read(bytes.data() + got, bytes.size() - got));
    if (n == 0) break;
    got += n;
  }
  if (got != bytes.size()) return absl::InternalError("raw AMC reader stopped early");
  return bytes;
}

}  // namespace motionq::storage
