#include "storage/raw_amc_reader.h"

#include <utility>

#include "storage/internal/compression.h"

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

}  // namespace motionq::storage
