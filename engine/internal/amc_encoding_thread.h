// Runs a storage::RawAmcEncoder on a thread of its own, so that hashing and compressing an
// upload overlap parsing it on the RPC thread: the upload then waits for the slower of the two
// instead of their sum.
//
// Not thread-safe: one producer (the upload's RPC thread) calls Append and Finish. Chunks are
// shared, so the producer may go on reading a chunk it has appended. The worker is joined by
// Finish, or by the destructor, which drops whatever is still queued.
#ifndef MOTIONQ_ENGINE_INTERNAL_AMC_ENCODING_THREAD_H_
#define MOTIONQ_ENGINE_INTERNAL_AMC_ENCODING_THREAD_H_

#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "storage/raw_amc_encoder.h"

namespace motionq::engine::internal {

class AmcEncodingThread {
 public:
  explicit AmcEncodingThread(storage::RawAmcEncoder encoder);
  ~AmcEncodingThread();
  AmcEncodingThread(const AmcEncodingThread&) = delete;
  AmcEncodingThread& operator=(const AmcEncodingThread&) = delete;

  void Append(std::shared_ptr<const std::string> chunk);
  // Waits for every appended chunk to be encoded. Call once.
  absl::StatusOr<storage::EncodedAmc> Finish();

 private:
  void Run();

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::shared_ptr<const std::string>> queue_;  // guarded by mutex_
  bool closed_ = false;                                   // guarded by mutex_
  bool abandoned_ = false;                                // guarded by mutex_
  storage::RawAmcEncoder encoder_;                        // the worker's until it is joined
  absl::Status status_;                                   // the worker's until it is joined
  std::thread worker_;
};

}  // namespace motionq::engine::internal

#endif  // MOTIONQ_ENGINE_INTERNAL_AMC_ENCODING_THREAD_H_
