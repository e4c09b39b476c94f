#include "core/quantization.h"

#include "core/window_features.h"
#include "util/status.h"

namespace motionq {

std::vector<SymbolRun> RunLengthEncode(std::span<const Symbol> symbols) {
  std::vector<SymbolRun> runs;
  for (Symbol symbol : symbols) {
    if (!runs.empty() && runs.back().symbol == symbol) {
      ++runs.back().length;
    } else {
      runs.push_back({symbol, 1});
    }
  }
  return runs;
}

std::vector<Symbol> RunLengthDecode(std::span<const SymbolRun> runs) {
  std::vector<Symbol> symbols;
  for (const SymbolRun& run : runs) symbols.insert(symbols.end(), run.length, run.symbol);
  return symbols;
}

Histogram HistogramOf(std::span<const Symbol> symbols) {
  Histogram histogram{};
  if (symbols.empty()) return histogram;
  for (Symbol symbol : symbols) histogram[static_cast<int>(symbol)] += 1;
  for (double& bin : histogram) bin /= static_cast<double>(symbols.size());
  return histogram;
}

Histogram HistogramOf(std::span<const SymbolRun> runs) {
  Histogram histogram{};
  double total = 0;
  for (const SymbolRun& run : runs) {
    histogram[static_cast<int>(run.symbol)] += run.length;
    total += run.length;
  }
  if (total == 0) return histogram;
  for (double& bin : histogram) bin /= total;
  return histogram;
}

QuantizedClip QuantizeFeatures(const Codebook& codebook, const FeatureMatrix& features) {
  QuantizedClip clip;
  clip.symbols = codebook.Quantize(features);
  clip.runs = RunLengthEncode(clip.symbols);
  clip.histogram = HistogramOf(std::span<const Symbol>(clip.symbols));
  return clip;
}

absl::StatusOr<QuantizedClip> QuantizeMotion(const Codebook& codebook, const Motion& motion,
                                             const Skeleton& skeleton, const BodyPartMap& map) {
  MOTIONQ_ASSIGN_OR_RETURN(FeatureMatrix features,
                           ExtractFeatures(motion, skeleton, codebook.features(), map));
  return QuantizeFeatures(codebook, features);
}

}  // namespace motionq
