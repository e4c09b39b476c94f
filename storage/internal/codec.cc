#include "storage/internal/codec.h"

#include <bit>
#include <cstdint>
#include <cstring>

#include "absl/strings/str_cat.h"

namespace motionq::storage::internal {
namespace {

// The on-disk format is little-endian; copying host doubles as bytes relies on that.
static_assert(std::endian::native == std::endian::little,
              "storage blob codecs assume a little-endian host");

constexpr std::size_t kFeatureRowBytes = 3 * sizeof(double);
constexpr std::size_t kRunBytes = 1 + sizeof(std::uint32_t);
constexpr std::size_t kHistogramBytes = kSymbolCount * sizeof(double);

}  // namespace

std::string EncodeFeatures(const FeatureMatrix& features) {
  std::string blob(static_cast<std::size_t>(features.rows()) * kFeatureRowBytes, '\0');
  if (!blob.empty()) std::memcpy(blob.data(), features.data(), blob.size());
  return blob;
}

absl::StatusOr<FeatureMatrix> DecodeFeatures(std::string_view blob) {
  if (blob.size() % kFeatureRowBytes != 0) {
    return absl::DataLossError(absl::StrCat("feature blob of ", blob.size(),
                                            " bytes is not a whole number of 24-byte rows"));
  }
  FeatureMatrix features(static_cast<Eigen::Index>(blob.size() / kFeatureRowBytes), 3);
  if (!blob.empty()) std::memcpy(features.data(), blob.data(), blob.size());
  return features;
}

std::string EncodeRuns(const std::vector<SymbolRun>& runs) {
  std::string blob(runs.size() * kRunBytes, '\0');
  char* out = blob.data();
  for (const SymbolRun& run : runs) {
    *out = static_cast<char>(run.symbol);
    std::memcpy(out + 1, &run.length, sizeof(run.length));
    out += kRunBytes;
  }
  return blob;
}

absl::StatusOr<std::vector<SymbolRun>> DecodeRuns(std::string_view blob) {
  if (blob.size() % kRunBytes != 0) {
    return absl::DataLossError(
        absl::StrCat("run blob of ", blob.size(), " bytes is not a whole number of 5-byte runs"));
  }
  std::vector<SymbolRun> runs(blob.size() / kRunBytes);
  const char* in = blob.data();
  for (SymbolRun& run : runs) {
    auto symbol = static_cast<std::uint8_t>(*in);
    if (symbol >= kSymbolCount) {
      return absl::DataLossError(absl::StrCat("run blob holds symbol ", symbol, " (max 7)"));
    }
    run.symbol = static_cast<Symbol>(symbol);
    std::memcpy(&run.length, in + 1, sizeof(run.length));
    in += kRunBytes;
  }
  return runs;
}

std::string EncodeHistogram(const Histogram& histogram) {
  std::string blob(kHistogramBytes, '\0');
  std::memcpy(blob.data(), histogram.data(), kHistogramBytes);
  return blob;
}

absl::StatusOr<Histogram> DecodeHistogram(std::string_view blob) {
  if (blob.size() != kHistogramBytes) {
    return absl::DataLossError(
        absl::StrCat("histogram blob has ", blob.size(), " bytes; expected 64"));
  }
  Histogram histogram;
  std::memcpy(histogram.data(), blob.data(), kHistogramBytes);
  return histogram;
}

}  // namespace motionq::storage::internal
