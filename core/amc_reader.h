// Reads Acclaim motion files (AMC) into a Motion, incrementally or from a buffer or file.
//
// Format: header lines ('#' comments, :FULLY-SPECIFIED, :DEGREES or :RADIANS), then frames.
// A frame is a line holding only its number (1, 2, 3, ... in order) followed by one line per
// segment: the segment's name (case-insensitive) and exactly as many values as it has dofs,
// in any segment order. In a :FULLY-SPECIFIED file every segment with dofs must appear in every
// frame; otherwise a missing segment keeps its value from the previous frame (0 in frame 1).
// Values are stored as written, in the declared angle unit (the skeleton's if none is
// declared). Blank lines, CRLF or LF, commas and parentheses as separators are accepted.
//
// Errors: INVALID_ARGUMENT for malformed content, with "<source>:<line>: what was expected";
// RESOURCE_EXHAUSTED when the input exceeds max_bytes, a line exceeds max_line_length or there
// are more than max_frames frames; NOT_FOUND (from ReadAmcFile) for a missing file. On error
// no partial motion is returned. Memory is bounded by the text actually read (the matrix plus
// one pending partial line), never by a count the file declares.
#ifndef MOTIONQ_CORE_AMC_READER_H_
#define MOTIONQ_CORE_AMC_READER_H_

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/internal/line_splitter.h"
#include "core/motion.h"
#include "core/skeleton.h"

namespace motionq {

struct AmcReaderOptions {
  std::string source_name = "<amc>";  // used in error messages: "<source>:<line>: ..."
  double fps = kDefaultFps;           // AMC carries no rate; travels with the clip
  std::size_t max_bytes = std::size_t{1} << 30;
  std::size_t max_line_length = 4096;
  int max_frames = 120 * 3600;  // one hour at 120 fps
};

// Incremental reader: Feed() any chunking of the text, then Finish(). Holds a reference to the
// skeleton, which must outlive it. After an error every further call returns that error; after
// Finish() further calls return FAILED_PRECONDITION. Not thread-safe; movable, not copyable.
class AmcReader {
 public:
  AmcReader(const Skeleton& skeleton, AmcReaderOptions options = {});
  AmcReader(AmcReader&&) = default;
  AmcReader& operator=(AmcReader&&) = default;

  // Consumes the next piece of text. Lines and CRLF pairs may be split across chunks.
  absl::Status Feed(std::string_view chunk);

  // Reads the last line if it has no line end, validates the last frame and moves the matrix
  // out. An input without frames is an error.
  absl::StatusOr<Motion> Finish();

  // Frame numbers read so far (the last frame may still be incomplete).
  int frames_read() const { return frames_; }

 private:
  absl::Status ProcessLine(std::string_view line);
  absl::Status ProcessHeaderKeyword(std::string_view line);
  absl::Status StartFrame(std::string_view token, std::string_view line);
  absl::Status ProcessSegmentLine(std::string_view line);
  absl::Status CheckFrameComplete(bool at_end) const;
  int LookUpSegment(std::string_view name) const;
  absl::Status Error(std::string_view message) const;
  absl::Status Fail(absl::Status status);

  const Skeleton* skeleton_;
  AmcReaderOptions options_;
  absl::Status status_;
  bool finished_ = false;

  internal::LineSplitter lines_;

  bool fully_specified_ = false;
  bool angle_declared_ = false;
  int frames_ = 0;
  int frame_line_ = 0;         // line of the current frame's number
  int segments_in_frame_ = 0;  // distinct segments with dofs seen in the current frame
  int segments_with_dofs_ = 0;
  std::vector<int> column_;         // first column of each segment
  std::vector<int> dof_count_;      // values per line for each segment
  std::vector<int> seen_in_frame_;  // number of the frame that last listed each segment
  // next_segment_[s + 1]: the segment that followed segment s last time (s = -1: frame start).
  // AMC files repeat one segment order, so this guess is nearly always right.
  std::vector<int> next_segment_;
  int previous_segment_ = -1;
  Motion motion_;
};

absl::StatusOr<Motion> ParseAmc(std::string_view text, const Skeleton& skeleton,
                                const AmcReaderOptions& options = {});

// Streams the file through an AmcReader in chunks. An empty options.source_name or the default
// "<amc>" is replaced by `path`.
absl::StatusOr<Motion> ReadAmcFile(const std::string& path, const Skeleton& skeleton,
                                   AmcReaderOptions options = {});

}  // namespace motionq

#endif  // MOTIONQ_CORE_AMC_READER_H_
