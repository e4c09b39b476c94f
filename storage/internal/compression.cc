#include "storage/internal/compression.h"

#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <climits>
#include <utility>

#include "absl/strings/str_cat.h"
#include "util/status.h"

namespace motionq::storage::internal {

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

// The codec state over the compressed bytes. The frame's own content size is never trusted:
// output goes only into the caller's buffer, and a stream that would give more (or less) than
// the recorded size is reported, not followed.
class Decompressor::Stream {
 public:
  Stream(RawCodec codec, std::string compressed, std::size_t expected_size)
      : codec_(codec), compressed_(std::move(compressed)), expected_size_(expected_size) {}

  ~Stream() {
    if (zstd_ != nullptr) ZSTD_freeDCtx(zstd_);
    if (zlib_ready_) inflateEnd(&zlib_);
  }

  absl::Status Init() {
    if (codec_ == RawCodec::kZstd) {
      zstd_ = ZSTD_createDCtx();
      if (zstd_ == nullptr)
        return absl::InternalError("cannot create a zstd decompression context");
      return absl::OkStatus();
    }
    if (inflateInit(&zlib_) != Z_OK) return absl::InternalError("cannot set up zlib inflate");
    zlib_ready_ = true;
    return absl::OkStatus();
  }

  std::size_t expected_size() const { return expected_size_; }

  absl::StatusOr<std::size_t> Read(char* out, std::size_t capacity) {
    MOTIONQ_RETURN_IF_ERROR(error_);
    const std::size_t want = std::min(capacity, expected_size_ - produced_);
    std::size_t got = 0;
    while (got < want) {
      if (ended_) return Fail(absl::StrCat("the stream ends after ", produced_ + got, " bytes"));
      const std::size_t consumed_before = consumed_;
      MOTIONQ_ASSIGN_OR_RETURN(const std::size_t step, Step(out + got, want - got));
      if (step == 0 && consumed_ == consumed_before && !ended_) {
        return Fail(absl::StrCat("the stream is cut off after ", produced_ + got, " bytes"));
      }
      got += step;
    }
    produced_ += got;
    if (produced_ == expected_size_ && !end_checked_) MOTIONQ_RETURN_IF_ERROR(CheckEnd());
    return got;
  }

 private:
  // The recorded size has been produced: the stream must end exactly here.
  absl::Status CheckEnd() {
    while (!ended_) {
      char scratch = 0;
      const std::size_t consumed_before = consumed_;
      MOTIONQ_ASSIGN_OR_RETURN(const std::size_t step, Step(&scratch, 1));
      if (step > 0) return Fail("the stream holds more bytes than recorded");
      if (consumed_ == consumed_before && !ended_) return Fail("the stream is cut off at its end");
    }
    if (consumed_ != compressed_.size()) {
      return Fail(absl::StrCat(compressed_.size() - consumed_, " bytes follow the stream"));
    }
    end_checked_ = true;
    return absl::OkStatus();
  }

  // Decodes into out[0, capacity); advances consumed_, sets ended_ at the stream's end marker.
  absl::StatusOr<std::size_t> Step(char* out, std::size_t capacity) {
    if (codec_ == RawCodec::kZstd) {
      ZSTD_inBuffer in{compressed_.data(), compressed_.size(), consumed_};
      ZSTD_outBuffer output{out, capacity, 0};
      const std::size_t hint = ZSTD_decompressStream(zstd_, &output, &in);
      if (ZSTD_isError(hint)) return Fail(ZSTD_getErrorName(hint));
      consumed_ = in.pos;
      ended_ = hint == 0;
      return output.pos;
    }
    const std::size_t available = compressed_.size() - consumed_;
    zlib_.next_in = reinterpret_cast<Bytef*>(compressed_.data() + consumed_);
    zlib_.avail_in = static_cast<uInt>(std::min<std::size_t>(available, UINT_MAX));
    zlib_.next_out = reinterpret_cast<Bytef*>(out);
    zlib_.avail_out = static_cast<uInt>(std::min<std::size_t>(capacity, UINT_MAX));
    const uInt in_before = zlib_.avail_in;
    const uInt out_before = zlib_.avail_out;
    const int code = inflate(&zlib_, Z_NO_FLUSH);
    if (code != Z_OK && code != Z_STREAM_END && code != Z_BUF_ERROR) {
      return Fail(absl::StrCat("code ", code));
    }
    consumed_ += in_before - zlib_.avail_in;
    ended_ = code == Z_STREAM_END;
    return out_before - zlib_.avail_out;
  }

  absl::Status Fail(std::string_view detail) {
    error_ = absl::DataLossError(
        absl::StrCat("stored raw AMC does not expand to its recorded ", expected_size_, " bytes (",
                     std::string(RawCodecName(codec_)), ": ", std::string(detail), ")"));
    return error_;
  }

  const RawCodec codec_;
  std::string compressed_;
  const std::size_t expected_size_;
  ZSTD_DCtx* zstd_ = nullptr;
  z_stream zlib_{};
  bool zlib_ready_ = false;
  std::size_t consumed_ = 0;
  std::size_t produced_ = 0;
  bool ended_ = false;
  bool end_checked_ = false;
  absl::Status error_;
};

absl::StatusOr<Decompressor> Decompressor::Create(RawCodec codec, std::string compressed,
                                                  std::size_t expected_size) {
  auto stream = std::make_unique<Stream>(codec, std::move(compressed), expected_size);
  MOTIONQ_RETURN_IF_ERROR(stream->Init());
  return Decompressor(std::move(stream));
}

Decompressor::Decompressor(std::unique_ptr<Stream> stream) : stream_(std::move(stream)) {}
Decompressor::Decompressor(Decompressor&&) noexcept = default;
Decompressor& Decompressor::operator=(Decompressor&&) noexcept = default;
Decompressor::~Decompressor() = default;

std::size_t Decompressor::expected_size() const { return stream_->expected_size(); }

absl::StatusOr<std::size_t> Decompressor::Read(char* out, std::size_t capacity) {
  return stream_->Read(out, capacity);
}

absl::StatusOr<std::string> Decompress(RawCodec codec, std::string_view compressed,
                                       std::size_t expected_size) {
  MOTIONQ_ASSIGN_OR_RETURN(Decompressor decompressor,
                           Decompressor::Create(codec, std::string(compressed), expected_size));
  std::string out(expected_size, '\0');
  MOTIONQ_ASSIGN_OR_RETURN(const std::size_t size, decompressor.Read(out.data(), out.size()));
  if (size != expected_size) return absl::InternalError("short read from a complete stream");
  return out;
}

}  // namespace motionq::storage::internal
