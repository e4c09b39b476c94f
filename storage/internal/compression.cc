#include "storage/internal/compression.h"

#include <zlib.h>
#include <zstd.h>

#include "absl/strings/str_cat.h"

namespace motionq::storage::internal {
namespace {

absl::Status SizeMismatch(RawCodec codec, std::size_t expected_size, std::string_view detail) {
  return absl::DataLossError(
      absl::StrCat("stored raw AMC does not expand to its recorded ", expected_size, " bytes (",
                   std::string(RawCodecName(codec)), ": ", std::string(detail), ")"));
}

absl::StatusOr<std::string> ZlibDecompress(std::string_view compressed, std::size_t expected_size) {
  std::string out(expected_size, '\0');
  uLongf size = static_cast<uLongf>(expected_size);
  // A one-byte scratch keeps the destination pointer valid when the expected size is 0.
  Bytef scratch = 0;
  const int code = uncompress(expected_size == 0 ? &scratch : reinterpret_cast<Bytef*>(out.data()),
                              &size, reinterpret_cast<const Bytef*>(compressed.data()),
                              static_cast<uLong>(compressed.size()));
  if (code != Z_OK || size != expected_size) {
    return SizeMismatch(RawCodec::kZlib, expected_size, absl::StrCat("code ", code));
  }
  return out;
}

absl::StatusOr<std::string> ZstdDecompress(std::string_view compressed, std::size_t expected_size) {
  // The frame's own content size is not trusted: the output buffer is the recorded size, and
  // a frame that needs more (or gives less) is reported, not followed.
  std::string out(expected_size, '\0');
  const std::size_t size =
      ZSTD_decompress(out.data(), out.size(), compressed.data(), compressed.size());
  if (ZSTD_isError(size)) {
    return SizeMismatch(RawCodec::kZstd, expected_size, ZSTD_getErrorName(size));
  }
  if (size != expected_size) {
    return SizeMismatch(RawCodec::kZstd, expected_size, absl::StrCat("got ", size, " bytes"));
  }
  return out;
}

}  // namespace

std::string_view RawCodecName(RawCodec codec) {
  switch (codec) {
    case RawCodec::kZlib:
      return "zlib";
    case RawCodec::kZstd:
      return "zstd";
  }
  return "unknown";
}

absl::StatusOr<RawCodec> ParseRawCodec(std::string_view name) {
  for (RawCodec codec : {RawCodec::kZlib, RawCodec::kZstd}) {
    if (name == RawCodecName(codec)) return codec;
  }
  return absl::DataLossError(
      absl::StrCat("stored raw AMC has an unknown codec \"", std::string(name), "\""));
}

absl::StatusOr<std::string> Decompress(RawCodec codec, std::string_view compressed,
                                       std::size_t expected_size) {
  switch (codec) {
    case RawCodec::kZlib:
      return ZlibDecompress(compressed, expected_size);
    case RawCodec::kZstd:
      return ZstdDecompress(compressed, expected_size);
  }
  return absl::InternalError("unknown raw AMC codec");
}

}  // namespace motionq::storage::internal
