// Splits text that arrives in arbitrary chunks into lines, for the streaming readers (AMC, BVH).
//
// Lines end at LF; one CR before the LF is removed, so CRLF and LF files read alike, also when a
// chunk ends between the CR and the LF. Caps: the total bytes fed and the length of one line
// (without its line end); the partial line carried between chunks is never longer than that, so
// memory is bounded by the cap whatever the chunking. Errors are RESOURCE_EXHAUSTED with
// "<source>:<line>: ..."; after one, the caller is expected to stop feeding.
//
// Not thread-safe; movable.
#ifndef MOTIONQ_CORE_INTERNAL_LINE_SPLITTER_H_
#define MOTIONQ_CORE_INTERNAL_LINE_SPLITTER_H_

#include <cstddef>
#include <cstring>
#include <string>
#include <string_view>
#include <utility>

#include "absl/status/status.h"
#include "core/internal/text_scanner.h"

namespace motionq::internal {

class LineSplitter {
 public:
  LineSplitter(std::string source_name, std::size_t max_bytes, std::size_t max_line_length)
      : source_name_(std::move(source_name)),
        max_bytes_(max_bytes),
        max_line_length_(max_line_length) {}

  // Calls `process(line)` (returning absl::Status) for every line the chunk completes, in
  // order, with line_number() already counting it; stops at the first error and returns it.
  template <typename ProcessLine>
  absl::Status Feed(std::string_view chunk, ProcessLine&& process) {
    if (chunk.size() > max_bytes_ - bytes_fed_) {
      return absl::ResourceExhaustedError(StrCat(
          source_name_, ":", line_ + 1, ": input exceeds the limit of ", max_bytes_, " bytes"));
    }
    bytes_fed_ += chunk.size();
    // A line may end with CR before its LF; allow for it in the length check of partial lines.
    const std::size_t max_partial = max_line_length_ + 1;
    const char* pos = chunk.data();
    const char* const end = chunk.data() + chunk.size();
    if (!pending_.empty()) {
      const char* newline = static_cast<const char*>(std::memchr(pos, '\n', end - pos));
      const char* stop = newline == nullptr ? end : newline;
      if (pending_.size() + (stop - pos) > max_partial) return LineTooLong(line_ + 1);
      pending_.append(pos, stop);
      if (newline == nullptr) return absl::OkStatus();
      pos = newline + 1;
      absl::Status status = Deliver(pending_, process);
      pending_.clear();
      if (!status.ok()) return status;
    }
    while (pos != end) {
      const char* newline = static_cast<const char*>(std::memchr(pos, '\n', end - pos));
      if (newline == nullptr) break;
      if (absl::Status status = Deliver(std::string_view(pos, newline - pos), process);
          !status.ok()) {
        return status;
      }
      pos = newline + 1;
    }
    if (pos != end) {
      if (static_cast<std::size_t>(end - pos) > max_partial) return LineTooLong(line_ + 1);
      pending_.assign(pos, end);
    }
    return absl::OkStatus();
  }

  // Delivers the last line if the text did not end with a line end.
  template <typename ProcessLine>
  absl::Status Finish(ProcessLine&& process) {
    if (pending_.empty()) return absl::OkStatus();
    absl::Status status = Deliver(pending_, process);
    Clear();
    return status;
  }

  // Frees the partial line (after an error).
  void Clear() {
    pending_.clear();
    pending_.shrink_to_fit();
  }

  // 1-based number of the last line delivered (0 before the first).
  int line_number() const { return line_; }
  const std::string& source_name() const { return source_name_; }

 private:
  template <typename ProcessLine>
  absl::Status Deliver(std::string_view raw, ProcessLine& process) {
    ++line_;
    const std::string_view line = StripCarriageReturn(raw);
    if (line.size() > max_line_length_) return LineTooLong(line_);
    return process(line);
  }

  absl::Status LineTooLong(int line) const {
    return absl::ResourceExhaustedError(StrCat(
        source_name_, ":", line, ": line longer than the limit of ", max_line_length_, " bytes"));
  }

  std::string source_name_;
  std::size_t max_bytes_;
  std::size_t max_line_length_;
  std::string pending_;  // an incomplete line carried over from the previous chunk
  std::size_t bytes_fed_ = 0;
  int line_ = 0;
};

}  // namespace motionq::internal

#endif  // MOTIONQ_CORE_INTERNAL_LINE_SPLITTER_H_
