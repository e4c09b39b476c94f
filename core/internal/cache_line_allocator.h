// An allocator whose arrays start on a cache line, so that a vector scanned in 64-byte loads
// never has one straddle two lines (malloc aligns large blocks to 16 bytes only).
#ifndef MOTIONQ_CORE_INTERNAL_CACHE_LINE_ALLOCATOR_H_
#define MOTIONQ_CORE_INTERNAL_CACHE_LINE_ALLOCATOR_H_

#include <cstddef>
#include <new>

namespace motionq::internal {

inline constexpr std::size_t kCacheLineBytes = 64;

template <typename T>
struct CacheLineAllocator {
  using value_type = T;

  CacheLineAllocator() = default;
  template <typename U>
  CacheLineAllocator(const CacheLineAllocator<U>&) {}  // NOLINT: rebinding is implicit

  T* allocate(std::size_t n) {
    return static_cast<T*>(::operator new (n * sizeof(T), std::align_val_t{kCacheLineBytes}));
  }
  // Unsized: clang (the fuzz build) declares sized deallocation only with -fsized-deallocation.
  void deallocate(T* p, std::size_t) { ::operator delete (p, std::align_val_t{kCacheLineBytes}); }

  friend bool operator==(const CacheLineAllocator&, const CacheLineAllocator&) { return true; }
};

}  // namespace motionq::internal

#endif  // MOTIONQ_CORE_INTERNAL_CACHE_LINE_ALLOCATOR_H_
