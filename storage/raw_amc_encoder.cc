#include "storage/raw_amc_encoder.h"

#include <zstd.h>

#include <utility>

#include "absl/strings/str_cat.h"
#include "storage/internal/content_hash.h"
#include "util/status.h"

namespace motionq::storage {

struct RawAmcEncoder::State {
  internal::Sha256Digest digest;
  std::unique_ptr<ZSTD_CCtx, decltype(&ZSTD_freeCCtx)> zstd{nullptr, ZSTD_freeCCtx};
  EncodedAmc result;
  absl::Status status;
  bool finished = false;

  // Runs the compressor over `input` (empty with kEnd to close the frame), appending to the
  // result. The output grows by at least ZSTD_CStreamOutSize() at a time.
  absl::Status Compress(std::string_view input, ZSTD_EndDirective mode) {
    ZSTD_inBuffer in{input.data(), input.size(), 0};
    std::string& out = result.zstd;
    while (true) {
      const std::size_t used = out.size();
      out.resize(used + ZSTD_CStreamOutSize());
      ZSTD_outBuffer buffer{out.data() + used, out.size() - used, 0};
      const std::size_t remaining = ZSTD_compressStream2(zstd.get(), &buffer, &in, mode);
      out.resize(used + buffer.pos);
      if (ZSTD_isError(remaining)) {
        return absl::InternalError(
            absl::StrCat("zstd compression failed: ", ZSTD_getErrorName(remaining)));
      }
      const bool done = mode == ZSTD_e_end ? remaining == 0 : in.pos == in.size;
      if (done) return absl::OkStatus();
    }
  }
};

absl::StatusOr<RawAmcEncoder> RawAmcEncoder::Create(bool compress, int zstd_level) {
  if (zstd_level < kMinZstdLevel || zstd_level > kMaxZstdLevel) {
    return absl::InvalidArgumentError(
        absl::StrCat("zstd level ", zstd_level, " is not in ", kMinZstdLevel, "..", kMaxZstdLevel));
  }
  auto state = std::make_unique<State>();
  if (compress) {
    state->zstd.reset(ZSTD_createCCtx());
    if (state->zstd == nullptr) return absl::InternalError("cannot create a zstd context");
    // The checksum makes a damaged row DATA_LOSS on read instead of wrong text of the right size.
    ZSTD_CCtx_setParameter(state->zstd.get(), ZSTD_c_compressionLevel, zstd_level);
    ZSTD_CCtx_setParameter(state->zstd.get(), ZSTD_c_checksumFlag, 1);
    state->result.compressed = true;
  }
  return RawAmcEncoder(std::move(state));
}

RawAmcEncoder::RawAmcEncoder(std::unique_ptr<State> state) : state_(std::move(state)) {}
RawAmcEncoder::RawAmcEncoder(RawAmcEncoder&&) noexcept = default;
RawAmcEncoder& RawAmcEncoder::operator=(RawAmcEncoder&&) noexcept = default;
RawAmcEncoder::~RawAmcEncoder() = default;

absl::Status RawAmcEncoder::Append(std::string_view bytes) {
  State& s = *state_;
  if (s.finished) return absl::FailedPreconditionError("RawAmcEncoder::Append after Finish");
  if (!s.status.ok()) return s.status;
  s.digest.Update(bytes);
  s.result.size += static_cast<std::int64_t>(bytes.size());
  if (s.zstd != nullptr) s.status = s.Compress(bytes, ZSTD_e_continue);
  return s.status;
}

absl::StatusOr<EncodedAmc> RawAmcEncoder::Finish() {
  State& s = *state_;
  if (s.finished) return absl::FailedPreconditionError("RawAmcEncoder::Finish called twice");
  s.finished = true;
  MOTIONQ_RETURN_IF_ERROR(s.status);
  if (s.zstd != nullptr) MOTIONQ_RETURN_IF_ERROR(s.Compress({}, ZSTD_e_end));
  MOTIONQ_ASSIGN_OR_RETURN(s.result.content_hash, s.digest.FinishHex());
  return std::move(s.result);
}

absl::StatusOr<EncodedAmc> EncodeAmc(std::string_view bytes, bool compress, int zstd_level) {
  MOTIONQ_ASSIGN_OR_RETURN(RawAmcEncoder encoder, RawAmcEncoder::Create(compress, zstd_level));
  MOTIONQ_RETURN_IF_ERROR(encoder.Append(bytes));
  return encoder.Finish();
}

}  // namespace motionq::storage
