#include "server/process_tuning.h"

#include "absl/synchronization/mutex.h"
#include "util/parallel.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace motionq::server {

void TuneProcessForServing() {
#if defined(__GLIBC__)
  // 32 MiB is the largest mmap threshold glibc accepts on 64-bit.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 128 << 20);
  // Each arena keeps its own freed memory, and gRPC runs calls on a pool of threads: with the
  // default of 8 arenas per core an upload usually lands on a cold one. One per core suffices.
  mallopt(M_ARENA_MAX, UsableCores());
#endif
  absl::SetMutexDeadlockDetectionMode(absl::OnDeadlockCycle::kIgnore);
}

void ReleaseFreedMemory() {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

}  // namespace motionq::server
