// libFuzzer target for the BVH reader, whole and chunked. The first kChunkBytes bytes choose the
// sizes of the chunks fed to BvhReader (cycled; a 0 feeds an empty chunk), the rest is the BVH
// text. Parsing the text at once (ParseBvh) and in those chunks (BvhReader::Feed) must agree
// exactly: the same skeleton and motion, or the same error code and message. An accepted clip
// must be consistent: every joint's parent comes before it, channel offsets add up, and the
// values are frames x channels.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include "absl/status/statusor.h"
#include "core/bvh_reader.h"
#include "fuzz/chunked_input.h"

namespace {

using motionq::fuzz::kChunkBytes;

void Check(bool condition, const char* what) {
  if (!condition) {
    std::fprintf(stderr, "bvh_reader_fuzzer: %s\n", what);
    std::abort();
  }
}

absl::StatusOr<motionq::BvhClip> ParseChunked(std::string_view text, const std::uint8_t* sizes) {
  motionq::BvhReader reader;
  return motionq::fuzz::FeedInChunksAndFinish(reader, text, sizes);
}

void CheckConsistent(const motionq::BvhClip& clip) {
  const motionq::BvhSkeleton& skeleton = clip.skeleton;
  Check(!skeleton.joints.empty() && skeleton.joints[0].parent == -1, "no root");
  Check(skeleton.channel_offset.size() == skeleton.joints.size() + 1, "channel offsets size");
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
    const motionq::BvhJoint& joint = skeleton.joints[j];
    Check(j == 0 || (joint.parent >= 0 && static_cast<std::size_t>(joint.parent) < j),
          "a parent after its child");
    Check(!joint.end_site || joint.channels.empty(), "an End Site with channels");
    Check(joint.channels.size() <= 6, "more than 6 channels");
    Check(skeleton.channel_offset[j + 1] - skeleton.channel_offset[j] ==
              static_cast<int>(joint.channels.size()),
          "channel offsets do not add up");
  }
  const motionq::Motion& motion = clip.motion;
  Check(motion.channel_count == skeleton.channel_count() && motion.channel_count > 0,
        "channel count is not the skeleton's");
  Check(motion.frame_count() > 0, "a clip without frames was accepted");
  Check(motion.values.size() == static_cast<std::size_t>(motion.frame_count()) *
                                    static_cast<std::size_t>(motion.channel_count),
        "values are not frames x channels");
  Check(motion.fps > 0, "non-positive frame rate");
  Check(motion.frame_count() >= clip.declared_frames - 1 &&
            motion.frame_count() <= clip.declared_frames + 1,
        "row count more than one off 'Frames:'");
}

void CheckSame(const absl::StatusOr<motionq::BvhClip>& whole,
               const absl::StatusOr<motionq::BvhClip>& chunked) {
  Check(whole.ok() == chunked.ok(), "whole and chunked disagree on success");
  if (!whole.ok()) {
    Check(whole.status().code() == chunked.status().code(), "different error codes");
    Check(whole.status().message() == chunked.status().message(), "different error messages");
    Check(!whole.status().message().empty(), "empty error message");
    return;
  }
  CheckConsistent(*whole);
  Check(whole->skeleton.joints.size() == chunked->skeleton.joints.size(), "different joints");
  for (std::size_t j = 0; j < whole->skeleton.joints.size(); ++j) {
    const motionq::BvhJoint& a = whole->skeleton.joints[j];
    const motionq::BvhJoint& b = chunked->skeleton.joints[j];
    Check(a.name == b.name && a.parent == b.parent && a.channels == b.channels &&
              std::memcmp(a.offset.data(), b.offset.data(), sizeof(a.offset)) == 0,
          "different joint");
  }
  Check(whole->motion.fps == chunked->motion.fps, "different frame rates");
  Check(whole->motion.values.size() == chunked->motion.values.size(), "different value counts");
  Check(std::memcmp(whole->motion.values.data(), chunked->motion.values.data(),
                    whole->motion.values.size() * sizeof(double)) == 0,
        "different values");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < kChunkBytes) return -1;  // not a usable input: keep it out of the corpus
  const std::string_view text(reinterpret_cast<const char*>(data) + kChunkBytes,
                              size - kChunkBytes);
  CheckSame(motionq::ParseBvh(text), ParseChunked(text, data));
  return 0;
}
