// UploadAdmission: a bound on the clip streams (UploadClip, SearchByExample) the server works on
// at once. Each stream holds up to --max-upload-bytes of AMC text plus its parsed frames in
// memory, so this bound (with the upload size bound) caps the memory uploads can take. A stream
// beyond the bound is refused at once with RESOURCE_EXHAUSTED instead of being queued, so an
// overloaded server answers quickly and clients can back off.
//
// Thread-safe. A Ticket releases its place when destroyed; the admission must outlive tickets.
#ifndef MOTIONQ_SERVER_UPLOAD_ADMISSION_H_
#define MOTIONQ_SERVER_UPLOAD_ADMISSION_H_

#include <atomic>
#include <optional>

namespace motionq::server {

inline constexpr int kDefaultMaxConcurrentUploads = 4;

class UploadAdmission {
 public:
  class Ticket {
   public:
    Ticket(Ticket&& other) noexcept : admission_(other.admission_) { other.admission_ = nullptr; }
    Ticket(const Ticket&) = delete;
    Ticket& operator=(const Ticket&) = delete;
    Ticket& operator=(Ticket&&) = delete;
    ~Ticket() {
      if (admission_ != nullptr) admission_->in_flight_.fetch_sub(1);
    }

   private:
    friend class UploadAdmission;
    explicit Ticket(UploadAdmission* admission) : admission_(admission) {}
    UploadAdmission* admission_;
  };

  // `limit` >= 1.
  explicit UploadAdmission(int limit) : limit_(limit) {}

  // A ticket when fewer than limit() streams are in flight, nullopt otherwise.
  std::optional<Ticket> TryAdmit();

  int limit() const { return limit_; }
  int in_flight() const { return in_flight_.load(); }

 private:
  const int limit_;
  std::atomic<int> in_flight_{0};
};

}  // namespace motionq::server

#endif  // MOTIONQ_SERVER_UPLOAD_ADMISSION_H_
