#include "tests/testing/log_capture.h"

#include <spdlog/sinks/base_sink.h>
#include <spdlog/spdlog.h>

#include <condition_variable>
#include <mutex>
#include <vector>

namespace motionq::testing {

class LogCapture::Sink : public spdlog::sinks::base_sink<std::mutex> {
 public:
  std::vector<std::string> Lines() const {
    std::lock_guard<std::mutex> lock(lines_mutex_);
    return lines_;
  }

  int Count(const std::string& text) const {
    std::lock_guard<std::mutex> lock(lines_mutex_);
    return CountLocked(text);
  }

  bool WaitFor(const std::string& text, int count, std::chrono::milliseconds timeout) const {
    std::unique_lock<std::mutex> lock(lines_mutex_);
    return logged_.wait_for(lock, timeout, [&] { return CountLocked(text) >= count; });
  }

 protected:
  void sink_it_(const spdlog::details::log_msg& message) override {
    {
      std::lock_guard<std::mutex> lock(lines_mutex_);
      lines_.emplace_back(message.payload.data(), message.payload.size());
    }
    logged_.notify_all();
  }
  void flush_() override {}

 private:
  int CountLocked(const std::string& text) const {
    int count = 0;
    for (const std::string& line : lines_) count += line.find(text) != std::string::npos;
    return count;
  }

  mutable std::mutex lines_mutex_;
  mutable std::condition_variable logged_;
  std::vector<std::string> lines_;  // guarded by lines_mutex_
};

LogCapture::LogCapture(spdlog::level::level_enum level)
    : sink_(std::make_shared<Sink>()), previous_(spdlog::default_logger()) {
  auto logger = std::make_shared<spdlog::logger>("capture", sink_);
  logger->set_level(level);
  spdlog::set_default_logger(std::move(logger));
}

LogCapture::~LogCapture() { spdlog::set_default_logger(previous_); }

std::string LogCapture::Text() const {
  std::string text;
  for (const std::string& line : sink_->Lines()) text += line + "\n";
  return text;
}

int LogCapture::Count(const std::string& text) const { return sink_->Count(text); }

bool LogCapture::WaitFor(const std::string& text, int count,
                         std::chrono::milliseconds timeout) const {
  return sink_->WaitFor(text, count, timeout);
}

}  // namespace motionq::testing
