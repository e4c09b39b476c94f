// Runs independent pieces of work over a few threads.
//
// Thread safety: `body` runs concurrently on up to `threads` threads (the caller's among them)
// and must be safe for that; distinct indices never run at once on one element.
#ifndef MOTIONQ_UTIL_PARALLEL_H_
#define MOTIONQ_UTIL_PARALLEL_H_

#include <cstddef>
#include <functional>

namespace motionq {

// Calls body(i) once for every i in [0, count), over `threads` threads (at least one: the
// caller's), each taking the next index when it is done with one. Returns when all are done.
void ParallelFor(std::size_t count, int threads, const std::function<void(std::size_t)>& body);

}  // namespace motionq

#endif  // MOTIONQ_UTIL_PARALLEL_H_
