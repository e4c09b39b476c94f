// libFuzzer target for CodebookFromBytes: any bytes give a Codebook or an error, never a crash.
// An accepted codebook must survive a round trip (serialise, parse, serialise: same bytes) and
// quantize finite features to valid symbols, since the server trusts a loaded codebook.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "core/codebook_file.h"

namespace {

void Check(bool condition, const char* what) {
  if (!condition) {
    std::fprintf(stderr, "codebook_file_fuzzer: %s\n", what);
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const auto codebook = motionq::CodebookFromBytes(bytes);
  if (!codebook.ok()) {
    Check(!codebook.status().message().empty(), "empty error message");
    return 0;
  }
  const std::string serialised = motionq::CodebookToBytes(*codebook);
  const auto again = motionq::CodebookFromBytes(serialised);
  Check(again.ok(), "a serialised valid codebook is rejected");
  Check(motionq::CodebookToBytes(*again) == serialised, "round trip changes the bytes");

  motionq::FeatureMatrix features(4, 3);
  features << 0, 0, 0, 1, 2, 3, 1e-9, 50, 0.5, 1e6, 1e-300, 7;
  for (const motionq::Symbol symbol : codebook->Quantize(features)) {
    Check(static_cast<int>(symbol) >= 0 && static_cast<int>(symbol) < motionq::kSymbolCount,
          "symbol out of range");
  }
  return 0;
}
