#include "server/upload_admission.h"

namespace motionq::server {

std::optional<UploadAdmission::Ticket> UploadAdmission::Admit(
    std::chrono::steady_clock::time_point deadline) {
  std::unique_lock<std::mutex> lock(mutex_);
  ++waiting_;
  const bool admitted = released_.wait_until(lock, deadline, [&] { return in_flight_ < limit_; });
  --waiting_;
  if (!admitted) return std::nullopt;
  ++in_flight_;
  return Ticket(this);
}

int UploadAdmission::in_flight() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return in_flight_;
}

int UploadAdmission::waiting() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return waiting_;
}

void UploadAdmission::Release() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    --in_flight_;
  }
  released_.notify_one();
}

}  // namespace motionq::server
