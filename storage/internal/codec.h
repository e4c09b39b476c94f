// Blob layouts of the values MotionStore keeps in BLOB columns. All little-endian, no header:
//   features:  rows x 3 float64, row-major (exact, so re-quantization sees what ingest saw)
//   runs:      per run 1 byte symbol + uint32 length
//   histogram: 8 float64
// Decoders reject blobs of the wrong size or with impossible values with DATA_LOSS, since such
// a blob can only come from a damaged file.
#ifndef MOTIONQ_STORAGE_INTERNAL_CODEC_H_
#define MOTIONQ_STORAGE_INTERNAL_CODEC_H_

#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "core/symbol.h"

namespace motionq::storage::internal {

std::string EncodeFeatures(const FeatureMatrix& features);
absl::StatusOr<FeatureMatrix> DecodeFeatures(std::string_view blob);

std::string EncodeRuns(const std::vector<SymbolRun>& runs);
absl::StatusOr<std::vector<SymbolRun>> DecodeRuns(std::string_view blob);

std::string EncodeHistogram(const Histogram& histogram);
absl::StatusOr<Histogram> DecodeHistogram(std::string_view blob);

}  // namespace motionq::storage::internal

#endif  // MOTIONQ_STORAGE_INTERNAL_CODEC_H_
