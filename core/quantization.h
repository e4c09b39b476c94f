// A clip's semantic quantization: its per-window symbol sequence, the run-length form of that
// sequence and its 8-bin histogram (the paper's sections 4.2 step 5 and 5).
//
// Pure functions, thread-safe.
#ifndef MOTIONQ_CORE_QUANTIZATION_H_
#define MOTIONQ_CORE_QUANTIZATION_H_

#include <span>
#include <vector>

#include "absl/status/statusor.h"
#include "core/body_parts.h"
#include "core/codebook.h"
#include "core/motion.h"
#include "core/skeleton.h"
#include "core/symbol.h"

namespace motionq {

struct QuantizedClip {
  std::vector<Symbol> symbols;  // one per window
  std::vector<SymbolRun> runs;  // run-length form of `symbols`
  Histogram histogram{};        // fraction of windows per symbol; sums to 1
};

std::vector<SymbolRun> RunLengthEncode(std::span<const Symbol> symbols);
std::vector<Symbol> RunLengthDecode(std::span<const SymbolRun> runs);

// Fraction of windows per symbol. An empty sequence has the all-zero histogram (the only case
// that does not sum to 1; ExtractFeatures never yields an empty clip).
Histogram HistogramOf(std::span<const Symbol> symbols);
Histogram HistogramOf(std::span<const SymbolRun> runs);

QuantizedClip QuantizeFeatures(const Codebook& codebook, const FeatureMatrix& features);

// Features (with the codebook's FeatureConfig) then quantization; errors as ExtractFeatures.
absl::StatusOr<QuantizedClip> QuantizeMotion(const Codebook& codebook, const Motion& motion,
                                             const Skeleton& skeleton,
                                             const BodyPartMap& map = CmuBodyPartMap());

}  // namespace motionq

#endif  // MOTIONQ_CORE_QUANTIZATION_H_
