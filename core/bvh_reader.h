// Reads BVH (Biovision hierarchy) motion files into a skeleton and a Motion, incrementally or
// from a buffer or file.
//
// Format: "HIERARCHY", one ROOT block, "MOTION", "Frames: N", "Frame Time: T", then one line per
// frame holding one value per channel. A ROOT or JOINT block holds an OFFSET (3 numbers), then
// optionally CHANNELS (a count from 0 to 6 and that many distinct names among Xposition,
// Yposition, Zposition, Xrotation, Yrotation, Zrotation, in any order), then any number of
// JOINT and End Site blocks; an End Site block holds an OFFSET only. A joint without CHANNELS has
// none. The opening brace may end the ROOT / JOINT / End Site line or stand on the next one.
// Keywords and channel names are case-insensitive; joint names (the rest of the line, so they may
// contain blanks or ':' as in "mixamorig:Hips") must be distinct, ignoring case. Blanks and tabs
// separate tokens; CRLF or LF; blank lines anywhere; a UTF-8 byte order mark is skipped.
//
// Frames: the frame rate is 1 / Frame Time, rounded to the nearest whole number when within 0.01%
// of it (files print the time to a few digits: 0.0083333 s is 120 fps). Values are stored as
// written, angles in degrees. The row count may differ from "Frames:" by one either way (a rest
// frame counted or not, a common exporter slip); any larger difference is an error, so a
// truncated file is not mistaken for a short clip.
//
// Errors: INVALID_ARGUMENT for malformed content, with "<source>:<line>: what was expected";
// RESOURCE_EXHAUSTED when the input exceeds max_bytes, a line exceeds max_line_length, or there
// are more than max_joints joints (End Sites included), max_channels channels or max_frames
// frames; NOT_FOUND (from ReadBvhFile) for a missing file. On error nothing partial is returned.
// Memory is bounded by the text actually read, never by a count the file declares.
#ifndef MOTIONQ_CORE_BVH_READER_H_
#define MOTIONQ_CORE_BVH_READER_H_

#include <cstddef>
#include <string>
#include <string_view>
#include <unordered_set>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/bvh_skeleton.h"
#include "core/internal/line_splitter.h"
#include "core/motion.h"

namespace motionq {

struct BvhReaderOptions {
  std::string source_name = "<bvh>";  // used in error messages: "<source>:<line>: ..."
  std::size_t max_bytes = std::size_t{1} << 30;
  std::size_t max_line_length = std::size_t{1} << 16;
  int max_joints = 1024;
  int max_channels = 4096;
  int max_frames = 120 * 3600;  // one hour at 120 fps
};

struct BvhClip {
  BvhSkeleton skeleton;
  Motion motion;  // channel_count = skeleton.channel_count(), degrees, fps from Frame Time
  int declared_frames = 0;  // the "Frames:" count
};

// Incremental reader: Feed() any chunking of the text, then Finish(). After an error every
// further call returns that error; after Finish() further calls return FAILED_PRECONDITION. Not
// thread-safe; movable, not copyable.
class BvhReader {
 public:
  explicit BvhReader(BvhReaderOptions options = {});
  BvhReader(BvhReader&&) = default;
  BvhReader& operator=(BvhReader&&) = default;

  // The size of the whole text, when the caller knows it: the frame matrix is then allocated
  // once, for the declared frame count but at most for as many frames as `bytes` can hold, not
  // grown as the frames arrive. Growing reallocates and copies it about log2(frames) times, and
  // with glibc's default malloc the fresh pages of every copy fault: on cgspeed's 01_01 that
  // costs 5x as much as parsing the numbers. Call before the first Feed.
  void SetSizeHint(std::size_t bytes) { size_hint_ = bytes; }

  // Consumes the next piece of text. Lines and CRLF pairs may be split across chunks.
  absl::Status Feed(std::string_view chunk);

  // Reads the last line if it has no line end, checks the frame count and moves the clip out.
  // An input without frames is an error.
  absl::StatusOr<BvhClip> Finish();

  // Finish() for a text that holds the HIERARCHY section alone (nothing from MOTION on), as a
  // stored skeleton does.
  absl::StatusOr<BvhSkeleton> FinishHierarchy();

  // The skeleton, once its ROOT block has closed (nullptr before).
  const BvhSkeleton* skeleton() const {
    return stage_ >= Stage::kMotionKeyword ? &skeleton_ : nullptr;
  }
  int frames_read() const { return frames_; }

 private:
  enum class Stage {
    kHierarchyKeyword,
    kRootKeyword,
    kOpenBrace,  // after ROOT / JOINT / End Site without a brace on its line
    kJointBody,
    kMotionKeyword,
    kFrameCount,
    kFrameTime,
    kFrameData,
  };

  absl::Status ProcessLine(std::string_view line);
  absl::Status ProcessHierarchyLine(std::string_view line);
  absl::Status ProcessJointBodyLine(std::string_view keyword, std::string_view line);
  absl::Status StartJoint(std::string_view keyword, std::string_view rest, bool end_site);
  absl::Status ReadOffset(std::string_view rest);
  absl::Status ReadChannels(std::string_view rest);
  absl::Status CloseJoint();
  absl::Status ReadFrameCount(std::string_view line);
  absl::Status ReadFrameTime(std::string_view line);
  absl::Status ReadFrame(std::string_view line);
  absl::Status FinishText();
  std::string DescribeColumn(int column) const;
  std::string JointLabel(int joint) const;
  absl::Status Error(std::string_view message) const;
  absl::Status Exhausted(std::string_view message) const;
  absl::Status Fail(absl::Status status);

  BvhReaderOptions options_;
  internal::LineSplitter lines_;
  absl::Status status_;
  bool finished_ = false;

  Stage stage_ = Stage::kHierarchyKeyword;
  BvhSkeleton skeleton_;
  std::vector<int> open_;  // joints whose block is open, innermost last
  // Per joint: whether its OFFSET / CHANNELS / first child were seen.
  std::vector<char> has_offset_, has_channels_, has_child_;
  std::unordered_set<std::string> lower_names_;  // joint names seen, ASCII lower case
  int channels_declared_ = 0;
  int frame_count_line_ = 0;
  int declared_frames_ = 0;
  int frames_ = 0;
  std::size_t size_hint_ = 0;
  Motion motion_;
};

absl::StatusOr<BvhClip> ParseBvh(std::string_view text, const BvhReaderOptions& options = {});

// A HIERARCHY section alone (see FinishHierarchy).
absl::StatusOr<BvhSkeleton> ParseBvhHierarchy(std::string_view text,
                                              const BvhReaderOptions& options = {});

// Streams the file through a BvhReader in chunks. An empty options.source_name or the default
// "<bvh>" is replaced by `path`.
absl::StatusOr<BvhClip> ReadBvhFile(const std::string& path, BvhReaderOptions options = {});

}  // namespace motionq

#endif  // MOTIONQ_CORE_BVH_READER_H_
