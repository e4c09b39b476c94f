// Helpers shared by the ASF/AMC/BVH reader and writer tests: small skeletons, the shipped clips,
// an independent frame count, and checks of "<source>:<line>: ..." errors.
#ifndef MOTIONQ_TESTS_CORE_ACCLAIM_TEST_UTIL_H_
#define MOTIONQ_TESTS_CORE_ACCLAIM_TEST_UTIL_H_

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <random>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "tests/testing/files.h"

namespace motionq::testing {

// A small skeleton: root plus lhipjoint (no dofs), lfemur (rx ry rz) and ltibia (rx), so
// 6 + 3 + 1 = 10 channels.
inline constexpr char kTinyAsf[] = R"(# a small skeleton
:version 1.10
:name TINY
:units
  mass 1.0
  length 0.45
  angle deg
:documentation
   first line of notes
   second line
:root
   order TX TY TZ RX RY RZ
   axis XYZ
   position 0 0 0
   orientation 0 0 0
:bonedata
  begin
     id 1
     name lhipjoint
     direction 0.6 -0.6 0.3
     length 2.6
     axis 0 0 0  XYZ
  end
  begin
     id 2
     name lfemur
     direction 0.34 -0.94 0
     length 6.9
     axis 0 0 20  XYZ
    dof rx ry rz
    limits (-160.0 20.0)
           (-70.0 70.0)
           (-60.0 70.0)
  end
  begin
     id 3
     name ltibia
     direction 0.34 -0.94 0
     length 7.4
     axis 0 0 20 XYZ
    dof rx
    limits (-10.0 170.0)
  end
:hierarchy
  begin
    root lhipjoint
    lhipjoint lfemur
    lfemur ltibia
  end
)";

// A shipped clip in tests/data and the skeleton that reads it.
struct ShippedClip {
  std::string amc;
  std::string asf;
};

inline void PrintTo(const ShippedClip& clip, std::ostream* out) {
  *out << clip.amc << " with " << clip.asf;
}

// Every .amc in tests/data, read with its subject's ASF ("07_01.amc" -> "07.asf"), or 07.asf
// for subjects without one (CMU subjects 08 and 141).
inline std::vector<ShippedClip> ShippedClips() {
  namespace fs = std::filesystem;
  std::vector<ShippedClip> clips;
  for (const fs::directory_entry& entry : fs::directory_iterator(MOTIONQ_TEST_DATA_DIR)) {
    if (entry.path().extension() != ".amc") continue;
    const std::string stem = entry.path().stem().string();
    std::string asf = stem.substr(0, stem.find('_')) + ".asf";
    if (!fs::exists(fs::path(MOTIONQ_TEST_DATA_DIR) / asf)) asf = "07.asf";
    clips.push_back({entry.path().filename().string(), asf});
  }
  std::sort(clips.begin(), clips.end(),
            [](const ShippedClip& a, const ShippedClip& b) { return a.amc < b.amc; });
  return clips;
}

// Frames in an AMC text counted without the reader: lines that hold only an integer.
inline int CountBareIntegerLines(std::string_view text) {
  int count = 0;
  std::istringstream lines{std::string(text)};
  for (std::string line; std::getline(lines, line);) {
    std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos) continue;
    std::size_t last = line.find_last_not_of(" \t\r");
    bool digits = true;
    for (std::size_t i = first; i <= last; ++i) digits &= line[i] >= '0' && line[i] <= '9';
    count += digits;
  }
  return count;
}

// `text` with its one occurrence of `from` replaced by `to`.
inline std::string ReplaceOnce(std::string text, std::string_view from, std::string_view to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not in the text";
  if (at == std::string::npos) return text;
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << "'" << from << "' is not unique";
  return text.replace(at, from.size(), to);
}

// 1-based number of the line on which `needle` first occurs in `text` (0 if it does not).
inline int LineOf(std::string_view text, std::string_view needle) {
  const std::size_t at = text.find(needle);
  if (at == std::string_view::npos) return 0;
  int line = 1;
  for (std::size_t i = 0; i < at; ++i) line += text[i] == '\n';
  return line;
}

// `text` after `edits` random single-byte edits (overwrite, insert or delete), with bytes
// biased towards the characters that matter to the Acclaim grammar.
inline std::string Mutate(std::string text, std::mt19937& random, int edits) {
  static constexpr char kInteresting[] = "0123456789 .-+e\n\r#:(),\0\xff";
  std::uniform_int_distribution<int> kind(0, 2), byte(0, 255);
  std::uniform_int_distribution<std::size_t> pick(0, sizeof(kInteresting) - 2);
  for (int i = 0; i < edits && !text.empty(); ++i) {
    const std::size_t at = std::uniform_int_distribution<std::size_t>(0, text.size() - 1)(random);
    const char c = kind(random) == 0 ? static_cast<char>(byte(random)) : kInteresting[pick(random)];
    switch (kind(random)) {
      case 0:
        text[at] = c;
        break;
      case 1:
        text.insert(text.begin() + static_cast<std::ptrdiff_t>(at), c);
        break;
      default:
        text.erase(at, 1);
    }
  }
  return text;
}

// Expects `status` to have `code` and a message starting "<source>:<line>: " and containing
// `fragment`.
inline void ExpectErrorAt(const absl::Status& status, absl::StatusCode code,
                          std::string_view source, int line, std::string_view fragment) {
  EXPECT_EQ(status.code(), code) << status;
  const std::string message(status.message());
  const std::string prefix = std::string(source) + ":" + std::to_string(line) + ": ";
  EXPECT_EQ(message.rfind(prefix, 0), 0u) << "expected prefix '" << prefix << "' in: " << message;
  EXPECT_NE(message.find(fragment), std::string::npos)
      << "expected '" << fragment << "' in: " << message;
}

// Feeds `text` to a fresh streaming `reader` (AmcReader, BvhReader) in `piece`-byte chunks up to
// the first error, then finishes it: Finish, and that first error if Feed reported one, must
// equal `whole` (the status of parsing the text at once), and the error must stick.
template <typename Reader>
void ExpectSameErrorWhenChunked(Reader reader, std::string_view text, std::size_t piece,
                                const absl::Status& whole) {
  absl::Status first_error;
  for (std::size_t pos = 0; pos < text.size() && first_error.ok(); pos += piece) {
    first_error = reader.Feed(text.substr(pos, piece));
  }
  const absl::Status finished = reader.Finish().status();
  EXPECT_FALSE(finished.ok());
  EXPECT_EQ(finished, whole);
  if (!first_error.ok()) {
    EXPECT_EQ(first_error, whole);
    EXPECT_EQ(reader.Feed("1\n"), whole);
  }
}

}  // namespace motionq::testing

#endif  // MOTIONQ_TESTS_CORE_ACCLAIM_TEST_UTIL_H_
