#include "core/amc_reader.h"

#include <cmath>
#include <cstring>
#include <utility>

#include "core/internal/text_scanner.h"
#include "util/file.h"
#include "util/status.h"

namespace motionq {
namespace {

using internal::NumberError;
using internal::Quote;
using internal::TokenScanner;

bool ChannelLayoutIsConsistent(const Skeleton& skeleton) {
  const std::vector<int>& offset = skeleton.channel_offset;
  if (skeleton.segments.empty() || offset.size() != skeleton.segments.size() + 1) return false;
  if (offset.front() != 0 || offset.back() != skeleton.channel_count()) return false;
  for (std::size_t s = 0; s < skeleton.segments.size(); ++s) {
    if (offset[s + 1] - offset[s] != static_cast<int>(skeleton.segments[s].dofs.size())) {
      return false;
    }
  }
  return true;
}

bool StartsLikeInteger(char c) { return (c >= '0' && c <= '9') || c == '-' || c == '+'; }

}  // namespace

AmcReader::AmcReader(const Skeleton& skeleton, AmcReaderOptions options)
    : skeleton_(&skeleton),
      options_(std::move(options)),
      lines_(options_.source_name, options_.max_bytes, options_.max_line_length) {
  motion_.angle_unit = skeleton.units.angle;
  if (!(std::isfinite(options_.fps) && options_.fps > 0)) {
    status_ = absl::InvalidArgumentError(internal::StrCat(
        options_.source_name, ": frame rate must be positive, got ", options_.fps));
    return;
  }
  if (!ChannelLayoutIsConsistent(skeleton)) {
    status_ = absl::InvalidArgumentError(
        internal::StrCat(options_.source_name,
                         ": the skeleton has no consistent channel layout (read it with "
                         "ParseAsf)"));
    return;
  }
  const int segment_count = static_cast<int>(skeleton.segments.size());
  motion_.channel_count = skeleton.channel_count();
  column_.assign(skeleton.channel_offset.begin(), skeleton.channel_offset.end() - 1);
  for (int s = 0; s < segment_count; ++s) {
    dof_count_.push_back(skeleton.channel_offset[s + 1] - skeleton.channel_offset[s]);
    if (dof_count_.back() > 0) ++segments_with_dofs_;
  }
  seen_in_frame_.assign(segment_count, 0);
  next_segment_.assign(segment_count + 1, 0);
}

absl::Status AmcReader::Error(std::string_view message) const {
  const int line = lines_.line_number();
  if (line == 0)
    return absl::InvalidArgumentError(internal::StrCat(options_.source_name, ": ", message));
  return absl::InvalidArgumentError(
      internal::StrCat(options_.source_name, ":", line, ": ", message));
}

absl::Status AmcReader::Fail(absl::Status status) {
  status_ = status;
  lines_.Clear();
  motion_ = Motion();
  return status;
}

absl::Status AmcReader::Feed(std::string_view chunk) {
  if (!status_.ok()) return status_;
  if (finished_) return absl::FailedPreconditionError("AmcReader::Feed after Finish");
  absl::Status status =
      lines_.Feed(chunk, [this](std::string_view line) { return ProcessLine(line); });
  if (!status.ok()) return Fail(std::move(status));
  return absl::OkStatus();
}

absl::StatusOr<Motion> AmcReader::Finish() {
  if (!status_.ok()) return status_;
  if (finished_) return absl::FailedPreconditionError("AmcReader::Finish called twice");
  finished_ = true;
  if (absl::Status status =
          lines_.Finish([this](std::string_view line) { return ProcessLine(line); });
      !status.ok()) {
    return Fail(std::move(status));
  }
  if (frames_ == 0) return Fail(Error("no frames: expected a frame number line such as '1'"));
  if (absl::Status status = CheckFrameComplete(/*at_end=*/true); !status.ok()) {
    return Fail(std::move(status));
  }
  motion_.fps = options_.fps;
  return std::move(motion_);
}

absl::Status AmcReader::ProcessLine(std::string_view line) {
  absl::Status status;
  std::size_t first = 0;
  while (first < line.size() && (line[first] == ' ' || line[first] == '\t')) ++first;
  if (first == line.size()) {
    return absl::OkStatus();
  } else if (line[first] == '#') {
    // A comment; checked only for binary bytes.
  } else if (line[first] == ':') {
    status = ProcessHeaderKeyword(line.substr(first + 1));
  } else if (StartsLikeInteger(line[first])) {
    TokenScanner scanner(line);
    std::string_view token = scanner.NextToken();
    status = StartFrame(token, line);
  } else {
    status = ProcessSegmentLine(line);
  }
  // Report binary garbage as such rather than as whatever it happened to break.
  if (status.ok() && line[first] != '#') return status;
  if (std::size_t bad = internal::FindBinaryByte(line); bad != std::string_view::npos) {
    return Error(
        internal::StrCat("binary data (byte ", Quote(line.substr(bad, 1)), ") in a text file"));
  }
  return status;
}

absl::Status AmcReader::ProcessHeaderKeyword(std::string_view rest) {
  TokenScanner scanner(rest);
  std::string_view keyword = scanner.NextToken();
  if (frames_ > 0) {
    return Error(internal::StrCat("header keyword ", Quote(internal::StrCat(":", keyword)),
                                  " after frame data"));
  }
  if (scanner.HasToken()) {
    return Error(internal::StrCat("unexpected ", Quote(scanner.NextToken()), " after :", keyword));
  }
  if (internal::EqualsIgnoreCase(keyword, "FULLY-SPECIFIED")) {
    fully_specified_ = true;
    return absl::OkStatus();
  }
  const bool degrees = internal::EqualsIgnoreCase(keyword, "DEGREES");
  if (degrees || internal::EqualsIgnoreCase(keyword, "RADIANS")) {
    const AngleUnit unit = degrees ? AngleUnit::kDegrees : AngleUnit::kRadians;
    if (angle_declared_ && motion_.angle_unit != unit) {
      return Error("both :DEGREES and :RADIANS declared");
    }
    angle_declared_ = true;
    motion_.angle_unit = unit;
    return absl::OkStatus();
  }
  return Error(internal::StrCat("unknown header keyword ", Quote(internal::StrCat(":", keyword)),
                                "; expected :FULLY-SPECIFIED, :DEGREES or :RADIANS"));
}

absl::Status AmcReader::StartFrame(std::string_view token, std::string_view line) {
  std::optional<std::int64_t> number = internal::ParseInt(token);
  TokenScanner rest(line);
  rest.NextToken();
  if (!number.has_value() || rest.HasToken()) {
    return Error(internal::StrCat("expected frame number ", frames_ + 1, " alone on its line, got ",
                                  Quote(line)));
  }
  MOTIONQ_RETURN_IF_ERROR(CheckFrameComplete(/*at_end=*/false));
  if (*number != frames_ + 1) {
    return Error(internal::StrCat(
        "expected frame number ", frames_ + 1, ", got ", *number,
        frames_ == 0 ? " (frames are numbered from 1)" : " (frame numbers must increase by 1)"));
  }
  if (frames_ >= options_.max_frames) {
    return absl::ResourceExhaustedError(
        internal::StrCat(options_.source_name, ":", lines_.line_number(),
                         ": more than the limit of ", options_.max_frames, " frames"));
  }
  ++frames_;
  frame_line_ = lines_.line_number();
  segments_in_frame_ = 0;
  previous_segment_ = -1;
  std::vector<double>& values = motion_.values;
  const std::size_t columns = static_cast<std::size_t>(motion_.channel_count);
  const std::size_t row = values.size();
  values.resize(row + columns);
  if (!fully_specified_ && row >= columns) {
    // Segments a partial frame leaves out keep their previous values.
    std::memcpy(values.data() + row, values.data() + row - columns, columns * sizeof(double));
  }
  return absl::OkStatus();
}

int AmcReader::LookUpSegment(std::string_view name) const {
  const int guess = next_segment_[previous_segment_ + 1];
  if (name == skeleton_->segments[guess].name) return guess;
  std::optional<int> found = skeleton_->FindSegment(name);
  return found.has_value() ? *found : -1;
}

absl::Status AmcReader::ProcessSegmentLine(std::string_view line) {
  TokenScanner scanner(line);
  std::string_view name = scanner.NextToken();
  if (frames_ == 0) {
    return Error(
        internal::StrCat("expected frame number 1 before segment data, got ", Quote(line)));
  }
  const int segment = LookUpSegment(name);
  if (segment < 0) {
    return Error(internal::StrCat("segment ", Quote(name), " is not in the skeleton"));
  }
  if (seen_in_frame_[segment] == frames_) {
    return Error(internal::StrCat("segment ", Quote(name), " appears twice in frame ", frames_));
  }
  seen_in_frame_[segment] = frames_;
  next_segment_[previous_segment_ + 1] = segment;
  previous_segment_ = segment;
  const int expected = dof_count_[segment];
  if (expected > 0) ++segments_in_frame_;
  double* out =
      motion_.values.data() + motion_.values.size() - motion_.channel_count + column_[segment];
  for (int i = 0; i < expected; ++i) {
    std::string_view token;
    NumberError error = scanner.NextDouble(out + i, &token);
    if (error == NumberError::kMissing) {
      return Error(internal::StrCat("expected ", expected, " value", expected == 1 ? "" : "s",
                                    " for segment ", Quote(name), ", got ", i));
    }
    if (error != NumberError::kOk) {
      return Error(internal::StrCat("segment ", Quote(name), " value ", i + 1, ": ",
                                    internal::DescribeNumberError(error, token)));
    }
  }
  if (scanner.HasToken()) {
    return Error(internal::StrCat("expected ", expected, " value", expected == 1 ? "" : "s",
                                  " for segment ", Quote(name), ", got ",
                                  expected + scanner.CountRemainingTokens()));
  }
  return absl::OkStatus();
}

absl::Status AmcReader::CheckFrameComplete(bool at_end) const {
  if (!fully_specified_ || frames_ == 0 || segments_in_frame_ == segments_with_dofs_) {
    return absl::OkStatus();
  }
  std::string missing;
  int missing_count = 0;
  for (std::size_t s = 0; s < dof_count_.size(); ++s) {
    if (dof_count_[s] == 0 || seen_in_frame_[s] == frames_) continue;
    if (missing_count++ == 0) missing = Quote(skeleton_->segments[s].name);
  }
  if (missing_count > 1) missing += internal::StrCat(" and ", missing_count - 1, " more");
  return absl::InvalidArgumentError(internal::StrCat(
      options_.source_name, ":", frame_line_, ": ", at_end ? "truncated last frame " : "frame ",
      frames_, " has no line for segment ", missing, " (:FULLY-SPECIFIED needs every segment)"));
}

absl::StatusOr<Motion> ParseAmc(std::string_view text, const Skeleton& skeleton,
                                const AmcReaderOptions& options) {
  AmcReader reader(skeleton, options);
  MOTIONQ_RETURN_IF_ERROR(reader.Feed(text));
  return reader.Finish();
}

absl::StatusOr<Motion> ReadAmcFile(const std::string& path, const Skeleton& skeleton,
                                   AmcReaderOptions options) {
  if (options.source_name.empty() || options.source_name == AmcReaderOptions().source_name) {
    options.source_name = path;
  }
  AmcReader reader(skeleton, std::move(options));
  MOTIONQ_RETURN_IF_ERROR(
      ForEachFileChunk(path, [&reader](std::string_view chunk) { return reader.Feed(chunk); }));
  return reader.Finish();
}

}  // namespace motionq
