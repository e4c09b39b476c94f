// Display names of the eight semantic symbols, indexed by the numeric value of
// motionq.v1.Symbol (the paper's order null, T, A, L, TA, TL, AL, TAL). Constants only.
#ifndef MOTIONQ_CLIENT_SYMBOL_NAMES_H_
#define MOTIONQ_CLIENT_SYMBOL_NAMES_H_

#include <array>

#include "absl/strings/string_view.h"

namespace motionq::client {

inline constexpr int kSymbolCount = 8;
inline constexpr std::array<absl::string_view, kSymbolCount> kSymbolNames = {
    "null", "T", "A", "L", "TA", "TL", "AL", "TAL"};

// kSymbolNames[symbol], or "?" for a value outside [0, 8).
inline absl::string_view SymbolName(int symbol) {
  return symbol >= 0 && symbol < kSymbolCount ? kSymbolNames[symbol] : "?";
}

}  // namespace motionq::client

#endif  // MOTIONQ_CLIENT_SYMBOL_NAMES_H_
