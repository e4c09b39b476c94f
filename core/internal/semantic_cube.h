// The semantic cube: which of (torso, arms, legs) each symbol marks as active.
#ifndef MOTIONQ_CORE_INTERNAL_SEMANTIC_CUBE_H_
#define MOTIONQ_CORE_INTERNAL_SEMANTIC_CUBE_H_

#include <array>

#include "core/symbol.h"

namespace motionq::internal {

// Indexed by Symbol; columns torso, arms, legs.
inline constexpr std::array<std::array<bool, 3>, kSymbolCount> kSymbolActiveParts = {{
    {false, false, false},  // null
    {true, false, false},   // T
    {false, true, false},   // A
    {false, false, true},   // L
    {true, true, false},    // TA
    {true, false, true},    // TL
    {false, true, true},    // AL
    {true, true, true},     // TAL
}};

// A symbol as a point: 1 where body part `part` is active, 0 where not (their L1 distance is
// SymbolPartDistance).
inline float SymbolPartValue(Symbol symbol, int part) {
  return kSymbolActiveParts[static_cast<int>(symbol)][part] ? 1.0f : 0.0f;
}

// Number of body parts in which two symbols differ (0..3).
inline int SymbolPartDistance(Symbol a, Symbol b) {
  const auto& pa = kSymbolActiveParts[static_cast<int>(a)];
  const auto& pb = kSymbolActiveParts[static_cast<int>(b)];
  return (pa[0] != pb[0]) + (pa[1] != pb[1]) + (pa[2] != pb[2]);
}

}  // namespace motionq::internal

#endif  // MOTIONQ_CORE_INTERNAL_SEMANTIC_CUBE_H_
