// A kernel's lanes (one candidate or clip each) held as vector registers of one instruction set.
//
// GCC lowers an operation on a vector extension type wider than the target's registers lane by
// lane when it is a select or a comparison (16 doubles on AVX2: scalar code through the stack),
// so a kernel is written once over Lanes<T, kLanes, kBytes> and instantiated with each
// instruction set's register width (RegisterBytes) inside a function compiled for that set.
// Every operation rounds as the scalar one would; Min and Max select as std::min and std::max.
// A value type without state.
#ifndef MOTIONQ_SEARCH_INTERNAL_LANE_VECTORS_H_
#define MOTIONQ_SEARCH_INTERNAL_LANE_VECTORS_H_

#include <cstring>

#include "core/instruction_set.h"

namespace motionq::search::internal {

template <typename T, int kLanes, int kBytes>
struct Lanes {
  using Scalar = T;
  typedef T Vector __attribute__((vector_size(kBytes)));
  static constexpr int kWidth = kBytes / static_cast<int>(sizeof(T));
  static constexpr int kParts = kLanes / kWidth;
  static_assert(kParts * kWidth == kLanes);

  Vector part[kParts];

  // One copy per register: a copy of all of them would move 16 bytes at a time.
  [[gnu::always_inline]] static Lanes Load(const T* at) {
    Lanes x;
#pragma GCC unroll 16
    for (int p = 0; p < kParts; ++p) std::memcpy(&x.part[p], at + p * kWidth, kBytes);
    return x;
  }
  [[gnu::always_inline]] static Lanes All(T value) {
    Lanes x;
#pragma GCC unroll 16
    for (int p = 0; p < kParts; ++p) x.part[p] = Vector{} + value;
    return x;
  }
  [[gnu::always_inline]] void Store(T* at) const {
#pragma GCC unroll 16
    for (int p = 0; p < kParts; ++p) std::memcpy(at + p * kWidth, &part[p], kBytes);
  }

  [[gnu::always_inline]] friend Lanes operator+(const Lanes& a, const Lanes& b) {
    Lanes x;
#pragma GCC unroll 16
    for (int p = 0; p < kParts; ++p) x.part[p] = a.part[p] + b.part[p];
    return x;
  }
  [[gnu::always_inline]] friend Lanes operator-(const Lanes& a, const Lanes& b) {
    Lanes x;
#pragma GCC unroll 16
    for (int p = 0; p < kParts; ++p) x.part[p] = a.part[p] - b.part[p];
    return x;
  }
  [[gnu::always_inline]] friend Lanes operator*(const Lanes& a, const Lanes& b) {
    Lanes x;
#pragma GCC unroll 16
    for (int p = 0; p < kParts; ++p) x.part[p] = a.part[p] * b.part[p];
    return x;
  }
  [[gnu::always_inline]] friend Lanes operator|(const Lanes& a, const Lanes& b) {
    Lanes x;
#pragma GCC unroll 16
    for (int p = 0; p < kParts; ++p) x.part[p] = a.part[p] | b.part[p];
    return x;
  }
  [[gnu::always_inline]] friend Lanes Min(const Lanes& a, const Lanes& b) {
    Lanes x;
#pragma GCC unroll 16
    for (int p = 0; p < kParts; ++p) x.part[p] = b.part[p] < a.part[p] ? b.part[p] : a.part[p];
    return x;
  }
  // Per lane of positive floats, an estimate of 1 / sqrt(a) within a relative 1.5 * 2^-12 (the
  // architecture's bound for rsqrtps; rsqrt14ps: 2^-14). In assembly, because the intrinsics
  // cannot be called from code that is only later inlined into a function of their target.
  [[gnu::always_inline]] friend Lanes RsqrtEstimate(const Lanes& a) requires(sizeof(T) == 4) {
    Lanes x;
#pragma GCC unroll 16
    for (int p = 0; p < kParts; ++p) {
      if constexpr (kBytes == 16) {
        asm("rsqrtps %1, %0" : "=x"(x.part[p]) : "x"(a.part[p]));
      } else if constexpr (kBytes == 32) {
        asm("vrsqrtps %1, %0" : "=x"(x.part[p]) : "x"(a.part[p]));
      } else {
        asm("vrsqrt14ps %1, %0" : "=v"(x.part[p]) : "v"(a.part[p]));
      }
    }
    return x;
  }
  [[gnu::always_inline]] friend Lanes Max(const Lanes& a, const Lanes& b) {
    Lanes x;
#pragma GCC unroll 16
    for (int p = 0; p < kParts; ++p) x.part[p] = a.part[p] < b.part[p] ? b.part[p] : a.part[p];
    return x;
  }
};

// Per lane: a where `mask` is negative, else b.
template <typename T, typename Mask, int kLanes, int kBytes>
[[gnu::always_inline]] inline Lanes<T, kLanes, kBytes> WhereNegative(
    const Lanes<Mask, kLanes, kBytes>& mask, const Lanes<T, kLanes, kBytes>& a,
    const Lanes<T, kLanes, kBytes>& b) {
  static_assert(sizeof(Mask) == sizeof(T));
  Lanes<T, kLanes, kBytes> x;
#pragma GCC unroll 16
  for (int p = 0; p < Lanes<T, kLanes, kBytes>::kParts; ++p) {
    x.part[p] = mask.part[p] < 0 ? a.part[p] : b.part[p];
  }
  return x;
}

}  // namespace motionq::search::internal

#endif  // MOTIONQ_SEARCH_INTERNAL_LANE_VECTORS_H_
