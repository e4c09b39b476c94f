// The input layout of the streaming-reader fuzzers: the first kChunkBytes bytes of an input choose
// the sizes of the chunks its text (the rest) is fed in, cycled; all zero means one chunk, and
// a single 0 among others feeds an empty chunk.
#ifndef MOTIONQ_FUZZ_CHUNKED_INPUT_H_
#define MOTIONQ_FUZZ_CHUNKED_INPUT_H_

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace motionq::fuzz {

inline constexpr std::size_t kChunkBytes = 4;

// Feeds `text` to `reader` (AmcReader, BvhReader) in the chunks `sizes` (kChunkBytes of them)
// choose and returns what Finish returns. Errors are sticky: feeding goes on, as a client
// streaming an upload would, and Finish reports the first one.
template <typename Reader>
auto FeedInChunksAndFinish(Reader& reader, std::string_view text, const std::uint8_t* sizes) {
  bool all_zero = true;
  for (std::size_t i = 0; i < kChunkBytes; ++i) all_zero = all_zero && sizes[i] == 0;
  std::size_t offset = 0;
  for (std::size_t i = 0; offset < text.size(); i = (i + 1) % kChunkBytes) {
    const std::size_t size = all_zero ? text.size() : sizes[i];
    const std::string_view chunk = text.substr(offset, size);
    offset += chunk.size();
    reader.Feed(chunk).IgnoreError();
  }
  return reader.Finish();
}

}  // namespace motionq::fuzz

#endif  // MOTIONQ_FUZZ_CHUNKED_INPUT_H_
