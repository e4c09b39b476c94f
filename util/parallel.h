// Runs independent pieces of work over a few threads.
//
// Thread safety: `body` runs concurrently on up to `threads` threads (the caller's among them)
// and must be safe for that; distinct indices never run at once on one element. A WorkerPool
// may be shared by any number of callers at once.
#ifndef MOTIONQ_UTIL_PARALLEL_H_
#define MOTIONQ_UTIL_PARALLEL_H_

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace motionq {

// Helper threads kept for work that is too short to start threads for, such as one search.
class WorkerPool {
 public:
  // Up to `helpers` threads, started on first need; none when helpers <= 0.
  explicit WorkerPool(int helpers);
  ~WorkerPool();  // waits for the helpers to finish what they run
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int helpers() const { return max_helpers_; }

  // Calls body(part) once for every part in [0, parts), on the calling thread and on helpers
  // that are free. Parts no helper has taken when the caller is done with one run on the
  // caller, so a busy pool delays nothing. Returns when every part is done.
  void Run(int parts, const std::function<void(int)>& body);

 private:
  struct Job;
  void StartHelpers(int wanted);
  void HelperLoop();

  const int max_helpers_;
  std::mutex mutex_;
  std::condition_variable work_or_stop_, job_done_;
  std::deque<Job*> tickets_;  // one per part a helper may take
  std::vector<std::thread> threads_;
  bool stopping_ = false;
};

// The cores this process may run on (its CPU affinity, which container CPU sets restrict), at
// least 1.
int UsableCores();

// Calls body(i) once for every i in [0, count), over `threads` threads (at least one: the
// caller's), each taking the next index when it is done with one. Returns when all are done.
void ParallelFor(std::size_t count, int threads, const std::function<void(std::size_t)>& body);

}  // namespace motionq

#endif  // MOTIONQ_UTIL_PARALLEL_H_
