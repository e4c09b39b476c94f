#include "server/upload_admission.h"

namespace motionq::server {

std::optional<UploadAdmission::Ticket> UploadAdmission::Admit(
    std::chrono::steady_clock::time_point deadline) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!released_.wait_until(lock, deadline, [&] { return in_flight_ < limit_; })) {
    return std::nullopt;
  }
  ++in_flight_;
  return Ticket(this);
}

int UploadAdmission::in_flight() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return in_flight_;
}

void UploadAdmission::Release() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    --in_flight_;
  }
  released_.notify_one();
}

}  // namespace motionq::server
