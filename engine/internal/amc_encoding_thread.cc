#include "engine/internal/amc_encoding_thread.h"

#include <utility>

namespace motionq::engine::internal {

AmcEncodingThread::AmcEncodingThread(storage::RawAmcEncoder encoder)
    : encoder_(std::move(encoder)), worker_([this] { Run(); }) {}

AmcEncodingThread::~AmcEncodingThread() {
  if (!worker_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
    abandoned_ = true;
  }
  wake_.notify_one();
  worker_.join();
}

void AmcEncodingThread::Append(std::shared_ptr<const std::string> chunk) {
  {
    std::lock_guard lock(mutex_);
    queue_.push_back(std::move(chunk));
  }
  wake_.notify_one();
}

absl::StatusOr<storage::EncodedAmc> AmcEncodingThread::Finish() {
  if (!worker_.joinable()) return absl::FailedPreconditionError("AmcEncodingThread: finished");
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  wake_.notify_one();
  worker_.join();
  if (!status_.ok()) return status_;
  return encoder_.Finish();
}

void AmcEncodingThread::Run() {
  while (true) {
    std::shared_ptr<const std::string> chunk;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return !queue_.empty() || closed_; });
      if (abandoned_ || queue_.empty()) return;
      chunk = std::move(queue_.front());
      queue_.pop_front();
    }
    // After an error the rest is only drained: the upload fails at Finish.
    if (status_.ok()) status_ = encoder_.Append(*chunk);
  }
}

}  // namespace motionq::engine::internal
