#include "core/internal/line_splitter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace motionq::internal {
namespace {

using ::testing::ElementsAre;

// Feeds `chunks` and finishes; collects the lines with their numbers.
struct Collected {
  std::vector<std::string> lines;
  std::vector<int> numbers;
  absl::Status status;
};

Collected Split(const std::vector<std::string>& chunks, std::size_t max_bytes = 1 << 20,
                std::size_t max_line_length = 64) {
  LineSplitter splitter("src", max_bytes, max_line_length);
  Collected out;
  const auto collect = [&](std::string_view line) {
    out.lines.emplace_back(line);
    out.numbers.push_back(splitter.line_number());
    return line == "bad" ? absl::InvalidArgumentError("bad line") : absl::OkStatus();
  };
  for (const std::string& chunk : chunks) {
    out.status = splitter.Feed(chunk, collect);
    if (!out.status.ok()) return out;
  }
  out.status = splitter.Finish(collect);
  return out;
}

TEST(LineSplitterTest, SplitsLinesAnywhereAndDropsOneCarriageReturn) {
  const Collected whole = Split({"a\r\nbb\n\nccc\r\r\nd"});
  ASSERT_TRUE(whole.status.ok()) << whole.status;
  EXPECT_THAT(whole.lines, ElementsAre("a", "bb", "", "ccc\r", "d"));
  EXPECT_THAT(whole.numbers, ElementsAre(1, 2, 3, 4, 5));
  // CR and LF in different chunks, a line over three chunks, an empty chunk.
  const Collected pieces = Split({"a\r", "\nb", "", "b\n\nc", "c", "c\r\r", "\nd"});
  ASSERT_TRUE(pieces.status.ok()) << pieces.status;
  EXPECT_EQ(pieces.lines, whole.lines);
  EXPECT_EQ(pieces.numbers, whole.numbers);
}

TEST(LineSplitterTest, StopsAtTheFirstErrorOfTheCallback) {
  const Collected out = Split({"ok\nbad\nnever\n"});
  EXPECT_EQ(out.status, absl::InvalidArgumentError("bad line"));
  EXPECT_THAT(out.lines, ElementsAre("ok", "bad"));
}

TEST(LineSplitterTest, LineCapHoldsWithoutTheLineEndAndAcrossChunks) {
  // 64 bytes and a CRLF is at the cap; 65 is over it.
  EXPECT_TRUE(Split({std::string(64, 'x') + "\r\n"}).status.ok());
  const Collected over = Split({"a\n" + std::string(65, 'x') + "\n"});
  EXPECT_EQ(over.status.code(), absl::StatusCode::kResourceExhausted);
  EXPECT_EQ(over.status.message(), "src:2: line longer than the limit of 64 bytes");

  // A 1 MB line arriving in small chunks fails once it passes the cap, not at its end.
  LineSplitter splitter("src", std::size_t{1} << 30, 4096);
  const auto never = [](std::string_view) { return absl::InternalError("no line expected"); };
  const std::string piece(1000, '1');
  absl::Status status;
  int chunks = 0;
  while (status.ok() && chunks < 1000) {
    status = splitter.Feed(piece, never);
    ++chunks;
  }
  EXPECT_EQ(status.code(), absl::StatusCode::kResourceExhausted);
  EXPECT_EQ(status.message(), "src:1: line longer than the limit of 4096 bytes");
  EXPECT_EQ(chunks, 5);
}

TEST(LineSplitterTest, ByteCapCountsEveryChunk) {
  const Collected out = Split({"abc\n", "defg\n", "h"}, /*max_bytes=*/8);
  EXPECT_EQ(out.status.code(), absl::StatusCode::kResourceExhausted);
  EXPECT_EQ(out.status.message(), "src:2: input exceeds the limit of 8 bytes");
  EXPECT_THAT(out.lines, ElementsAre("abc"));
  EXPECT_TRUE(Split({"abc\n", "defg"}, /*max_bytes=*/8).status.ok());
}

}  // namespace
}  // namespace motionq::internal
