#include "server/upload_admission.h"

namespace motionq::server {

std::optional<UploadAdmission::Ticket> UploadAdmission::TryAdmit() {
  int current = in_flight_.load();
  do {
    if (current >= limit_) return std::nullopt;
  } while (!in_flight_.compare_exchange_weak(current, current + 1));
  return Ticket(this);
}

}  // namespace motionq::server
