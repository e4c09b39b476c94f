// The eight semantic symbols of the paper's Gaussian Mixture Semantic Space, and the
// value types built from them: run-length symbol sequences and 8-bin histograms.
#ifndef MOTIONQ_CORE_SYMBOL_H_
#define MOTIONQ_CORE_SYMBOL_H_

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

namespace motionq {

// Numbered in the paper's listing order (null, T, A, L, TA, TL, AL, TAL), which is also the
// order of motionq.v1.Symbol; it is not a bit mask of body parts.
enum class Symbol : std::uint8_t { kNull = 0, kT, kA, kL, kTA, kTL, kAL, kTAL };
inline constexpr int kSymbolCount = 8;

// "null", "T", "A", "L", "TA", "TL", "AL", "TAL".
std::string_view SymbolName(Symbol symbol);

// A run of `length` consecutive windows quantized to `symbol`.
struct SymbolRun {
  Symbol symbol = Symbol::kNull;
  std::uint32_t length = 0;
  friend bool operator==(const SymbolRun&, const SymbolRun&) = default;
};

// Fraction of a clip's windows per symbol, indexed by Symbol; sums to 1.
using Histogram = std::array<double, kSymbolCount>;

// One row per window: the largest singular values of the torso, arms and legs sub-matrices.
using FeatureMatrix = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

}  // namespace motionq

#endif  // MOTIONQ_CORE_SYMBOL_H_
