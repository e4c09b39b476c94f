#include "core/bvh_reader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <system_error>
#include <utility>

#include "core/internal/text_scanner.h"
#include "util/file.h"
#include "util/status.h"

namespace motionq {
namespace {

using internal::EqualsIgnoreCase;
using internal::NumberError;
using internal::Quote;
using internal::StrCat;
using internal::TokenScanner;

constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";
constexpr int kMaxChannelsPerJoint = 6;
// Frame Time is printed to a few significant digits; a rate this close to a whole number is it.
constexpr double kWholeRateTolerance = 1e-4;

bool IsBlank(char c) { return c == ' ' || c == '\t'; }

// The first blank-separated token of `line` and what follows it, leading blanks removed.
std::pair<std::string_view, std::string_view> SplitFirstWord(std::string_view line) {
  std::size_t end = 0;
  while (end < line.size() && !IsBlank(line[end])) ++end;
  std::size_t rest = end;
  while (rest < line.size() && IsBlank(line[rest])) ++rest;
  return {line.substr(0, end), line.substr(rest)};
}

std::string_view TrimBlanks(std::string_view text) {
  while (!text.empty() && IsBlank(text.front())) text.remove_prefix(1);
  while (!text.empty() && IsBlank(text.back())) text.remove_suffix(1);
  return text;
}

// For "Frames: 120" and label "Frames": the text after the colon; nullopt when `line` does not
// start with the label (case-insensitive) followed by optional blanks and a colon.
std::optional<std::string_view> AfterLabel(std::string_view line, std::string_view label) {
  if (line.size() < label.size() || !EqualsIgnoreCase(line.substr(0, label.size()), label)) {
    return std::nullopt;
  }
  std::string_view rest = TrimBlanks(line.substr(label.size()));
  if (rest.empty() || rest.front() != ':') return std::nullopt;
  return TrimBlanks(rest.substr(1));
}

// "Frame Time" written with any blanks between the words.
std::optional<std::string_view> AfterFrameTimeLabel(std::string_view line) {
  auto [first, rest] = SplitFirstWord(line);
  if (!EqualsIgnoreCase(first, "Frame")) return std::nullopt;
  return AfterLabel(rest, "Time");
}

std::string Plural(int count, std::string_view noun) {
  return StrCat(count, " ", noun, count == 1 ? "" : "s");
}

}  // namespace

BvhReader::BvhReader(BvhReaderOptions options)
    : options_(std::move(options)),
      lines_(options_.source_name, options_.max_bytes, options_.max_line_length) {
  motion_.angle_unit = AngleUnit::kDegrees;
}

absl::Status BvhReader::Error(std::string_view message) const {
  const int line = lines_.line_number();
  if (line == 0) return absl::InvalidArgumentError(StrCat(options_.source_name, ": ", message));
  return absl::InvalidArgumentError(StrCat(options_.source_name, ":", line, ": ", message));
}

absl::Status BvhReader::Exhausted(std::string_view message) const {
  return absl::ResourceExhaustedError(
      StrCat(options_.source_name, ":", lines_.line_number(), ": ", message));
}

absl::Status BvhReader::Fail(absl::Status status) {
  status_ = status;
  lines_.Clear();
  skeleton_ = BvhSkeleton();
  motion_ = Motion();
  return status;
}

absl::Status BvhReader::Feed(std::string_view chunk) {
  if (!status_.ok()) return status_;
  if (finished_) return absl::FailedPreconditionError("BvhReader::Feed after Finish");
  absl::Status status =
      lines_.Feed(chunk, [this](std::string_view line) { return ProcessLine(line); });
  if (!status.ok()) return Fail(std::move(status));
  return absl::OkStatus();
}

absl::Status BvhReader::FinishText() {
  if (!status_.ok()) return status_;
  if (finished_) return absl::FailedPreconditionError("BvhReader::Finish called twice");
  finished_ = true;
  return lines_.Finish([this](std::string_view line) { return ProcessLine(line); });
}

absl::StatusOr<BvhClip> BvhReader::Finish() {
  if (absl::Status status = FinishText(); !status.ok()) return Fail(std::move(status));
  switch (stage_) {
    case Stage::kHierarchyKeyword:
      return Fail(Error("empty input: expected HIERARCHY"));
    case Stage::kRootKeyword:
    case Stage::kOpenBrace:
    case Stage::kJointBody:
      return Fail(
          Error(StrCat("unexpected end of input inside the hierarchy (",
                       Plural(static_cast<int>(open_.size()), "block"), " not closed by '}')")));
    case Stage::kMotionKeyword:
      return Fail(Error("unexpected end of input: expected MOTION after the hierarchy"));
    case Stage::kFrameCount:
      return Fail(Error("unexpected end of input: expected 'Frames: N' after MOTION"));
    case Stage::kFrameTime:
      return Fail(Error("unexpected end of input: expected 'Frame Time: T' after 'Frames:'"));
    case Stage::kFrameData:
      break;
  }
  if (frames_ == 0) return Fail(Error("no frames: expected a line of values after 'Frame Time:'"));
  if (frames_ < declared_frames_ - 1) {
    return Fail(absl::InvalidArgumentError(
        StrCat(options_.source_name, ":", frame_count_line_, ": 'Frames: ", declared_frames_,
               "' but the file ends after ", Plural(frames_, "frame line"),
               " (truncated? at most one frame may be missing)")));
  }
  BvhClip clip;
  clip.declared_frames = declared_frames_;
  clip.motion = std::move(motion_);
  clip.skeleton = std::move(skeleton_);
  return clip;
}

absl::StatusOr<BvhSkeleton> BvhReader::FinishHierarchy() {
  if (absl::Status status = FinishText(); !status.ok()) return Fail(std::move(status));
  if (stage_ != Stage::kMotionKeyword) {
    return Fail(Error(stage_ < Stage::kMotionKeyword
                          ? "unexpected end of input: the hierarchy is incomplete"
                          : "expected the HIERARCHY section alone, got a MOTION section"));
  }
  return std::move(skeleton_);
}

absl::Status BvhReader::ProcessLine(std::string_view line) {
  if (stage_ == Stage::kFrameData) {
    absl::Status status = ReadFrame(line);
    if (status.ok() || status.code() != absl::StatusCode::kInvalidArgument) return status;
    // Report binary garbage as such rather than as whatever it happened to break.
    if (std::size_t bad = internal::FindBinaryByte(line); bad != std::string_view::npos) {
      return Error(StrCat("binary data (byte ", Quote(line.substr(bad, 1)), ") in a text file"));
    }
    return status;
  }
  if (lines_.line_number() == 1 && line.substr(0, kByteOrderMark.size()) == kByteOrderMark) {
    line.remove_prefix(kByteOrderMark.size());
  }
  if (std::size_t bad = internal::FindBinaryByte(line); bad != std::string_view::npos) {
    return Error(StrCat("binary data (byte ", Quote(line.substr(bad, 1)), ") in a text file"));
  }
  line = TrimBlanks(line);
  if (line.empty()) return absl::OkStatus();
  return ProcessHierarchyLine(line);
}

absl::Status BvhReader::ProcessHierarchyLine(std::string_view line) {
  auto [keyword, rest] = SplitFirstWord(line);
  switch (stage_) {
    case Stage::kHierarchyKeyword:
      if (!EqualsIgnoreCase(keyword, "HIERARCHY") || !rest.empty()) {
        return Error(StrCat("expected HIERARCHY, got ", Quote(line)));
      }
      stage_ = Stage::kRootKeyword;
      return absl::OkStatus();
    case Stage::kRootKeyword:
      if (!EqualsIgnoreCase(keyword, "ROOT")) {
        return Error(StrCat("expected 'ROOT name', got ", Quote(line)));
      }
      return StartJoint(keyword, rest, /*end_site=*/false);
    case Stage::kOpenBrace:
      if (line != "{") {
        return Error(StrCat("expected '{' to open the block of ", JointLabel(open_.back()),
                            ", got ", Quote(line)));
      }
      stage_ = Stage::kJointBody;
      return absl::OkStatus();
    case Stage::kJointBody:
      return ProcessJointBodyLine(keyword, line);
    case Stage::kMotionKeyword:
      if (EqualsIgnoreCase(keyword, "ROOT")) {
        return Error("a second ROOT: expected MOTION (one skeleton per file)");
      }
      if (!EqualsIgnoreCase(keyword, "MOTION") || !rest.empty()) {
        return Error(StrCat("expected MOTION after the hierarchy, got ", Quote(line)));
      }
      stage_ = Stage::kFrameCount;
      return absl::OkStatus();
    case Stage::kFrameCount:
      return ReadFrameCount(line);
    case Stage::kFrameTime:
      return ReadFrameTime(line);
    case Stage::kFrameData:
      break;
  }
  return absl::InternalError("BvhReader: frame data reached the hierarchy parser");
}

absl::Status BvhReader::ProcessJointBodyLine(std::string_view keyword, std::string_view line) {
  const int joint = open_.back();
  const std::string_view rest = SplitFirstWord(line).second;
  if (EqualsIgnoreCase(keyword, "OFFSET")) return ReadOffset(rest);
  if (EqualsIgnoreCase(keyword, "CHANNELS")) return ReadChannels(rest);
  if (line == "}") return CloseJoint();
  const bool end_site = EqualsIgnoreCase(keyword, "End");
  if (end_site || EqualsIgnoreCase(keyword, "JOINT")) {
    if (skeleton_.joints[joint].end_site) {
      return Error(
          StrCat("an End Site has no children: expected OFFSET or '}', got ", Quote(line)));
    }
    if (!has_offset_[joint]) {
      return Error(StrCat(JointLabel(joint), " needs its OFFSET before its first child"));
    }
    return StartJoint(keyword, rest, end_site);
  }
  if (EqualsIgnoreCase(keyword, "ROOT")) {
    return Error(StrCat("ROOT inside the block of ", JointLabel(joint),
                        ": expected JOINT (one skeleton per file)"));
  }
  return Error(StrCat("expected ",
                      skeleton_.joints[joint].end_site ? "OFFSET or '}'"
                                                       : "OFFSET, CHANNELS, JOINT, End Site or '}'",
                      " in the block of ", JointLabel(joint), ", got ", Quote(line)));
}

absl::Status BvhReader::StartJoint(std::string_view keyword, std::string_view rest, bool end_site) {
  bool brace = false;
  if (!rest.empty() && rest.back() == '{') {
    brace = true;
    rest = TrimBlanks(rest.substr(0, rest.size() - 1));
  }
  BvhJoint joint;
  joint.parent = open_.empty() ? -1 : open_.back();
  joint.end_site = end_site;
  if (end_site) {
    if (!EqualsIgnoreCase(rest, "Site")) {
      return Error(StrCat("expected 'End Site', got ", Quote(StrCat(keyword, " ", rest))));
    }
    joint.name = StrCat(skeleton_.joints[joint.parent].name, " End Site");
  } else {
    if (rest.empty()) {
      return Error(StrCat("expected a joint name after ", joint.parent < 0 ? "ROOT" : "JOINT"));
    }
    if (!lower_names_.insert(internal::AsciiLower(rest)).second) {
      return Error(
          StrCat("duplicate joint name ", Quote(rest), " (names are matched ignoring case)"));
    }
    joint.name = std::string(rest);
  }
  if (static_cast<int>(skeleton_.joints.size()) >= options_.max_joints) {
    return Exhausted(
        StrCat("more than the limit of ", options_.max_joints, " joints (End Sites included)"));
  }
  const int index = static_cast<int>(skeleton_.joints.size());
  if (joint.parent >= 0) {
    skeleton_.joints[joint.parent].children.push_back(index);
    has_child_[joint.parent] = 1;
  }
  skeleton_.joints.push_back(std::move(joint));
  has_offset_.push_back(0);
  has_channels_.push_back(0);
  has_child_.push_back(0);
  open_.push_back(index);
  stage_ = brace ? Stage::kJointBody : Stage::kOpenBrace;
  return absl::OkStatus();
}

absl::Status BvhReader::ReadOffset(std::string_view rest) {
  const int joint = open_.back();
  if (has_offset_[joint]) return Error(StrCat("second OFFSET for ", JointLabel(joint)));
  TokenScanner scanner(rest);
  std::array<double, 3>& offset = skeleton_.joints[joint].offset;
  for (int i = 0; i < 3; ++i) {
    std::string_view token;
    NumberError error = scanner.NextDouble(&offset[i], &token);
    if (error == NumberError::kMissing) {
      return Error(
          StrCat("expected OFFSET x y z (3 numbers) for ", JointLabel(joint), ", got ", i));
    }
    if (error != NumberError::kOk) {
      return Error(StrCat("OFFSET value ", i + 1, " of ", JointLabel(joint), ": ",
                          internal::DescribeNumberError(error, token)));
    }
  }
  if (scanner.HasToken()) {
    return Error(StrCat("expected OFFSET x y z (3 numbers) for ", JointLabel(joint), ", got ",
                        3 + scanner.CountRemainingTokens()));
  }
  has_offset_[joint] = 1;
  return absl::OkStatus();
}

absl::Status BvhReader::ReadChannels(std::string_view rest) {
  const int joint = open_.back();
  BvhJoint& target = skeleton_.joints[joint];
  if (target.end_site) return Error("an End Site has no CHANNELS: expected OFFSET or '}'");
  if (has_channels_[joint]) return Error(StrCat("second CHANNELS for ", JointLabel(joint)));
  if (has_child_[joint]) {
    return Error(StrCat("CHANNELS of ", JointLabel(joint),
                        " after its first child (the frame's value order would be ambiguous)"));
  }
  auto [count_token, names] = SplitFirstWord(rest);
  std::optional<std::int64_t> count = internal::ParseInt(count_token);
  if (!count.has_value() || *count < 0 || *count > kMaxChannelsPerJoint) {
    return Error(StrCat("expected a channel count from 0 to ", kMaxChannelsPerJoint,
                        " after CHANNELS, got ",
                        count_token.empty() ? "end of line" : Quote(count_token)));
  }
  std::vector<BvhChannel> channels;
  for (TokenScanner scanner(names); scanner.HasToken();) {
    const std::string_view name = scanner.NextToken();
    std::optional<BvhChannel> channel = ParseBvhChannel(name);
    if (!channel.has_value()) {
      return Error(
          StrCat("expected a channel name (Xposition, Yposition, Zposition, Xrotation, "
                 "Yrotation or Zrotation), got ",
                 Quote(name)));
    }
    for (BvhChannel seen : channels) {
      if (seen == *channel) {
        return Error(
            StrCat("channel ", BvhChannelName(*channel), " listed twice for ", JointLabel(joint)));
      }
    }
    channels.push_back(*channel);
  }
  const int listed = static_cast<int>(channels.size());
  if (listed != *count) {
    return Error(StrCat("CHANNELS ", *count, " for ", JointLabel(joint), " names ",
                        Plural(listed, "channel")));
  }
  if (channels_declared_ + listed > options_.max_channels) {
    return Exhausted(StrCat("more than the limit of ", options_.max_channels, " channels"));
  }
  channels_declared_ += listed;
  target.channels = std::move(channels);
  has_channels_[joint] = 1;
  return absl::OkStatus();
}

absl::Status BvhReader::CloseJoint() {
  const int joint = open_.back();
  if (!has_offset_[joint]) {
    return Error(StrCat("the block of ", JointLabel(joint), " closes without an OFFSET"));
  }
  open_.pop_back();
  if (!open_.empty()) return absl::OkStatus();
  stage_ = Stage::kMotionKeyword;
  skeleton_.channel_offset.clear();
  int column = 0;
  for (const BvhJoint& j : skeleton_.joints) {
    skeleton_.channel_offset.push_back(column);
    column += static_cast<int>(j.channels.size());
  }
  skeleton_.channel_offset.push_back(column);
  if (column == 0) return Error("the skeleton has no channels, so frames could hold no values");
  motion_.channel_count = column;
  return absl::OkStatus();
}

absl::Status BvhReader::ReadFrameCount(std::string_view line) {
  std::optional<std::string_view> value = AfterLabel(line, "Frames");
  std::optional<std::int64_t> count;
  if (value.has_value()) count = internal::ParseInt(*value);
  if (!count.has_value() || *count < 0) {
    return Error(StrCat("expected 'Frames: N' (a count of at least 0), got ", Quote(line)));
  }
  if (*count > options_.max_frames) {
    return Exhausted(StrCat("'Frames: ", *count, "' is more than the limit of ",
                            options_.max_frames, " frames"));
  }
  declared_frames_ = static_cast<int>(*count);
  if (size_hint_ > 0) {
    // A frame line holds at least one digit and one separator per value.
    const std::size_t row_values = static_cast<std::size_t>(motion_.channel_count);
    const std::size_t rows =
        std::min(static_cast<std::size_t>(declared_frames_) + 1, size_hint_ / (2 * row_values) + 1);
    motion_.values.reserve(rows * row_values);
  }
  frame_count_line_ = lines_.line_number();
  stage_ = Stage::kFrameTime;
  return absl::OkStatus();
}

absl::Status BvhReader::ReadFrameTime(std::string_view line) {
  std::optional<std::string_view> value = AfterFrameTimeLabel(line);
  double seconds = 0;
  if (!value.has_value() || internal::ParseFiniteDouble(*value, &seconds) != NumberError::kOk ||
      !(seconds > 0)) {
    return Error(StrCat("expected 'Frame Time: T' (seconds per frame, a positive number), got ",
                        Quote(line)));
  }
  double fps = 1.0 / seconds;
  if (!std::isfinite(fps)) {
    return Error(StrCat("Frame Time ", Quote(*value), " is too small to give a frame rate"));
  }
  const double whole = std::round(fps);
  if (whole > 0 && std::abs(fps - whole) <= kWholeRateTolerance * whole) fps = whole;
  motion_.fps = fps;
  stage_ = Stage::kFrameData;
  return absl::OkStatus();
}

std::string BvhReader::JointLabel(int joint) const {
  const BvhJoint& j = skeleton_.joints[joint];
  if (j.end_site) return StrCat("the End Site of joint ", Quote(skeleton_.joints[j.parent].name));
  return StrCat("joint ", Quote(j.name));
}

std::string BvhReader::DescribeColumn(int column) const {
  const std::vector<int>& offset = skeleton_.channel_offset;
  for (std::size_t j = 0; j + 1 < offset.size(); ++j) {
    if (column < offset[j + 1]) {
      return StrCat(skeleton_.joints[j].name, " ",
                    BvhChannelName(skeleton_.joints[j].channels[column - offset[j]]));
    }
  }
  return "?";
}

absl::Status BvhReader::ReadFrame(std::string_view line) {
  TokenScanner scanner(line);
  if (!scanner.HasToken()) {
    // Blank lines are allowed; a comment is not frame data either.
    if (TrimBlanks(line).empty()) return absl::OkStatus();
    return Error(
        StrCat("expected a frame of ", motion_.channel_count, " values, got ", Quote(line)));
  }
  if (frames_ >= options_.max_frames) {
    return Exhausted(StrCat("more than the limit of ", options_.max_frames, " frames"));
  }
  if (frames_ > declared_frames_) {
    return Error(StrCat("frame ", frames_ + 1, " is beyond the ", declared_frames_,
                        " frames declared by 'Frames:' at line ", frame_count_line_,
                        " (one more than declared is accepted)"));
  }
  const int columns = motion_.channel_count;
  std::vector<double>& values = motion_.values;
  const std::size_t row = values.size();
  values.resize(row + static_cast<std::size_t>(columns));
  double* out = values.data() + row;
  for (int c = 0; c < columns; ++c) {
    std::string_view token;
    NumberError error = scanner.NextDouble(out + c, &token);
    if (error == NumberError::kOk) continue;
    if (error == NumberError::kMissing) {
      return Error(StrCat("frame ", frames_ + 1, ": expected ", columns,
                          " values (one per channel), got ", c));
    }
    return Error(StrCat("frame ", frames_ + 1, ", value ", c + 1, " (", DescribeColumn(c),
                        "): ", internal::DescribeNumberError(error, token)));
  }
  if (scanner.HasToken()) {
    return Error(StrCat("frame ", frames_ + 1, ": expected ", columns,
                        " values (one per channel), got ",
                        columns + scanner.CountRemainingTokens()));
  }
  ++frames_;
  return absl::OkStatus();
}

absl::StatusOr<BvhClip> ParseBvh(std::string_view text, const BvhReaderOptions& options) {
  BvhReader reader(options);
  reader.SetSizeHint(text.size());
  MOTIONQ_RETURN_IF_ERROR(reader.Feed(text));
  return reader.Finish();
}

absl::StatusOr<BvhSkeleton> ParseBvhHierarchy(std::string_view text,
                                              const BvhReaderOptions& options) {
  BvhReader reader(options);
  MOTIONQ_RETURN_IF_ERROR(reader.Feed(text));
  return reader.FinishHierarchy();
}

absl::StatusOr<BvhClip> ReadBvhFile(const std::string& path, BvhReaderOptions options) {
  if (options.source_name.empty() || options.source_name == BvhReaderOptions().source_name) {
    options.source_name = path;
  }
  BvhReader reader(std::move(options));
  std::error_code error;
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (!error) reader.SetSizeHint(static_cast<std::size_t>(size));
  MOTIONQ_RETURN_IF_ERROR(
      ForEachFileChunk(path, [&reader](std::string_view chunk) { return reader.Feed(chunk); }));
  return reader.Finish();
}

}  // namespace motionq
