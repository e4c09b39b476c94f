// libFuzzer target for the AMC reader, whole and chunked. The first kChunkBytes bytes choose the
// sizes of the chunks fed to AmcReader (cycled; a 0 feeds an empty chunk), the rest is the AMC
// text. Parsing the text at once (ParseAmc) and in those chunks (AmcReader::Feed) must agree
// exactly: the same motion, or the same error code and message. Skeleton: tests/data/07.asf
// (the CMU 62-channel layout).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>

#include "absl/status/statusor.h"
#include "core/amc_reader.h"
#include "core/asf_reader.h"
#include "fuzz/chunked_input.h"

namespace {

using motionq::fuzz::kChunkBytes;

const motionq::Skeleton* skeleton = nullptr;

void Check(bool condition, const char* what) {
  if (!condition) {
    std::fprintf(stderr, "amc_reader_fuzzer: %s\n", what);
    std::abort();
  }
}

absl::StatusOr<motionq::Motion> ParseChunked(std::string_view text, const std::uint8_t* sizes) {
  motionq::AmcReader reader(*skeleton);
  return motionq::fuzz::FeedInChunksAndFinish(reader, text, sizes);
}

void CheckSame(const absl::StatusOr<motionq::Motion>& whole,
               const absl::StatusOr<motionq::Motion>& chunked) {
  Check(whole.ok() == chunked.ok(), "whole and chunked disagree on success");
  if (!whole.ok()) {
    Check(whole.status().code() == chunked.status().code(), "different error codes");
    Check(whole.status().message() == chunked.status().message(), "different error messages");
    Check(!whole.status().message().empty(), "empty error message");
    return;
  }
  Check(whole->channel_count == skeleton->channel_count(), "channel count is not the skeleton's");
  Check(whole->frame_count() > 0, "a motion without frames was accepted");
  Check(
      whole->values.size() == static_cast<std::size_t>(whole->frame_count()) * whole->channel_count,
      "values are not frames x channels");
  Check(whole->channel_count == chunked->channel_count, "different channel counts");
  Check(whole->angle_unit == chunked->angle_unit, "different angle units");
  Check(whole->values.size() == chunked->values.size(), "different value counts");
  Check(std::memcmp(whole->values.data(), chunked->values.data(),
                    whole->values.size() * sizeof(double)) == 0,
        "different values");
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) {
  auto parsed = motionq::ReadAsfFile(MOTIONQ_TEST_DATA_DIR "/07.asf");
  Check(parsed.ok(), "cannot read tests/data/07.asf");
  skeleton = new motionq::Skeleton(*std::move(parsed));
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < kChunkBytes) return -1;  // not a usable input: keep it out of the corpus
  const std::string_view text(reinterpret_cast<const char*>(data) + kChunkBytes,
                              size - kChunkBytes);
  CheckSame(motionq::ParseAmc(text, *skeleton), ParseChunked(text, data));
  return 0;
}
