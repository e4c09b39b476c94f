// UploadAdmission: a bound on the clip streams (UploadClip, SearchByExample) the server works on
// at once. Each stream holds up to --max-upload-bytes of AMC text plus its parsed frames in
// memory, so this bound (with the upload size bound) caps the memory uploads can take. A stream
// beyond the bound waits a short, bounded time for a place (bursts are smoothed, not refused)
// and is then refused with RESOURCE_EXHAUSTED instead of queueing without end, so an overloaded
// server answers and clients can back off.
//
// Thread-safe. A Ticket releases its place when destroyed; the admission must outlive tickets.
#ifndef MOTIONQ_SERVER_UPLOAD_ADMISSION_H_
#define MOTIONQ_SERVER_UPLOAD_ADMISSION_H_

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>

namespace motionq::server {

inline constexpr int kDefaultMaxConcurrentUploads = 4;
inline constexpr std::chrono::milliseconds kDefaultUploadAdmissionWait{5000};

class UploadAdmission {
 public:
  class Ticket {
   public:
    Ticket(Ticket&& other) noexcept : admission_(other.admission_) { other.admission_ = nullptr; }
    Ticket(const Ticket&) = delete;
    Ticket& operator=(const Ticket&) = delete;
    Ticket& operator=(Ticket&&) = delete;
    ~Ticket() {
      if (admission_ != nullptr) admission_->Release();
    }

   private:
    friend class UploadAdmission;
    explicit Ticket(UploadAdmission* admission) : admission_(admission) {}
    UploadAdmission* admission_;
  };

  // `limit` >= 1.
  explicit UploadAdmission(int limit) : limit_(limit) {}

  // A ticket as soon as fewer than limit() streams are in flight, waiting until `deadline` at
  // most; nullopt if there was no place by then.
  std::optional<Ticket> Admit(std::chrono::steady_clock::time_point deadline);

  int limit() const { return limit_; }
  int in_flight() const;
  // Streams inside Admit, waiting for a place.
  int waiting() const;

 private:
  void Release();

  const int limit_;
  mutable std::mutex mutex_;
  std::condition_variable released_;
  int in_flight_ = 0;  // guarded by mutex_
  int waiting_ = 0;    // guarded by mutex_
};

}  // namespace motionq::server

#endif  // MOTIONQ_SERVER_UPLOAD_ADMISSION_H_
