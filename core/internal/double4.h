// Four doubles as one value, for the small dense kernels of the window features.
//
// GCC 12 at -O2 vectorises only loops that need neither a remainder nor a runtime check, which
// excludes every loop whose length is a runtime dimension: plain loops in the kernels'
// target_clones("avx2") copies stay scalar. Written with this type, each operation is one AVX2
// instruction in the avx2 clone and two SSE2 instructions in the default one, at any
// optimisation level, with the same rounding as the scalar loop (no reassociation, no
// contraction across elements).
//
// Arrays of Double4 are views of double arrays whose length is a multiple of 4 (PadToDouble4);
// unaligned access is allowed, and GCC and Clang let vector types alias their element type.
#ifndef MOTIONQ_CORE_INTERNAL_DOUBLE4_H_
#define MOTIONQ_CORE_INTERNAL_DOUBLE4_H_

namespace motionq::internal {

typedef double Double4 __attribute__((vector_size(4 * sizeof(double)), aligned(sizeof(double))));

inline constexpr int kDouble4Lanes = 4;

// The smallest multiple of 4 that is >= n.
inline constexpr int PadToDouble4(int n) {
  return (n + kDouble4Lanes - 1) / kDouble4Lanes * kDouble4Lanes;
}

inline Double4* AsDouble4(double* p) { return reinterpret_cast<Double4*>(p); }
inline const Double4* AsDouble4(const double* p) { return reinterpret_cast<const Double4*>(p); }

}  // namespace motionq::internal

#endif  // MOTIONQ_CORE_INTERNAL_DOUBLE4_H_
