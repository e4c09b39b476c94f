// Captures what an in-process server logs (spdlog's default logger) for the duration of a test,
// so that a test can wait for the line that says an event happened instead of sleeping. Not
// thread-safe to construct or destroy; Lines and WaitFor may be called from any thread while
// other threads log.
#ifndef MOTIONQ_TESTS_TESTING_LOG_CAPTURE_H_
#define MOTIONQ_TESTS_TESTING_LOG_CAPTURE_H_

#include <spdlog/logger.h>

#include <chrono>
#include <memory>
#include <string>

namespace motionq::testing {

class LogCapture {
 public:
  // Makes a capturing logger at `level` the default one; the previous one comes back on
  // destruction.
  explicit LogCapture(spdlog::level::level_enum level = spdlog::level::info);
  ~LogCapture();
  LogCapture(const LogCapture&) = delete;
  LogCapture& operator=(const LogCapture&) = delete;

  // Everything logged so far, one message per line (without timestamps).
  std::string Text() const;
  // How many logged lines hold `text`.
  int Count(const std::string& text) const;
  // Waits until `count` lines hold `text` (true) or `timeout` passes (false).
  bool WaitFor(const std::string& text, int count, std::chrono::milliseconds timeout) const;

 private:
  class Sink;
  std::shared_ptr<Sink> sink_;
  std::shared_ptr<spdlog::logger> previous_;
};

}  // namespace motionq::testing

#endif  // MOTIONQ_TESTS_TESTING_LOG_CAPTURE_H_
