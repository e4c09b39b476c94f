#include "util/parallel.h"

#include <sched.h>

#include <algorithm>
#include <atomic>

namespace motionq {

struct WorkerPool::Job {
  const std::function<void(int)>* body = nullptr;
  int parts = 0;
  std::atomic<int> next{0};
  int running = 0;  // helpers inside RunParts; guarded by the pool's mutex

  void RunParts() {
    for (int part = next++; part < parts; part = next++) (*body)(part);
  }
};

WorkerPool::WorkerPool(int helpers) : max_helpers_(std::max(0, helpers)) {}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  work_or_stop_.notify_all();
  for (std::thread& thread : threads_) thread.join();
}

void WorkerPool::StartHelpers(int wanted) {
  const int target = std::min(wanted, max_helpers_);
  while (static_cast<int>(threads_.size()) < target)
    threads_.emplace_back([this] { HelperLoop(); });
}

void WorkerPool::Run(int parts, const std::function<void(int)>& body) {
  if (parts <= 0) return;
  Job job;
  job.body = &body;
  job.parts = parts;
  const int tickets = std::min(parts - 1, max_helpers_);
  if (tickets > 0) {
    {
      std::lock_guard lock(mutex_);
      StartHelpers(tickets);
      for (int t = 0; t < tickets; ++t) tickets_.push_back(&job);
    }
    work_or_stop_.notify_all();
  }
  job.RunParts();
  if (tickets == 0) return;
  // No helper may take the job from now on; those inside it finish their parts.
  std::unique_lock lock(mutex_);
  tickets_.erase(std::remove(tickets_.begin(), tickets_.end(), &job), tickets_.end());
  job_done_.wait(lock, [&] { return job.running == 0; });
}

void WorkerPool::HelperLoop() {
  std::unique_lock lock(mutex_);
  for (;;) {
    work_or_stop_.wait(lock, [&] { return stopping_ || !tickets_.empty(); });
    if (tickets_.empty()) return;  // stopping, nothing left
    Job* job = tickets_.front();
    tickets_.pop_front();
    ++job->running;
    lock.unlock();
    job->RunParts();
    lock.lock();
    if (--job->running == 0) job_done_.notify_all();
  }
}

int UsableCores() {
  cpu_set_t cores;
  if (sched_getaffinity(0, sizeof cores, &cores) == 0) return std::max(1, CPU_COUNT(&cores));
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

void ParallelFor(std::size_t count, int threads, const std::function<void(std::size_t)>& body) {
  std::atomic<std::size_t> next{0};
  // No more threads than pieces of work; the caller's thread is one of them.
  const int workers = static_cast<int>(std::min<std::size_t>(
      static_cast<std::size_t>(std::max(1, threads)), std::max<std::size_t>(count, 1)));
  WorkerPool pool(workers - 1);
  pool.Run(workers, [&](int) {
    for (std::size_t i = next++; i < count; i = next++) body(i);
  });
}

}  // namespace motionq
