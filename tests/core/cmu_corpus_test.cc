// Reads every clip of the shared CMU corpus (MOTIONQ_SHARED_DATA_DIR/cmu) with its subject's
// skeleton, or 07.asf for subjects 08 and 141 that have none, and checks each frame count
// against MANIFEST.tsv. Skips when the corpus is absent (it is not part of the repository).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/amc_reader.h"
#include "core/asf_reader.h"

namespace motionq {
namespace {

namespace fs = std::filesystem;

fs::path CorpusDir() { return fs::path(MOTIONQ_SHARED_DATA_DIR) / "cmu"; }

// MANIFEST.tsv: file -> frames, found by header name.
std::map<std::string, int> ReadManifestFrames(const fs::path& manifest) {
  std::ifstream in(manifest);
  std::map<std::string, int> frames;
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::istringstream fields(line); std::getline(fields, line, '\t');) header.push_back(line);
  std::size_t file_column = header.size(), frames_column = header.size();
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == "file") file_column = i;
    if (header[i] == "frames") frames_column = i;
  }
  EXPECT_LT(file_column, header.size());
  EXPECT_LT(frames_column, header.size());
  while (std::getline(in, line)) {
    std::vector<std::string> row;
    for (std::istringstream fields(line); std::getline(fields, line, '\t');) row.push_back(line);
    if (row.size() > std::max(file_column, frames_column)) {
      frames[row[file_column]] = std::stoi(row[frames_column]);
    }
  }
  return frames;
}

bool HasCrlf(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return head.find("\r\n") != std::string::npos;
}

TEST(CmuCorpusTest, EveryClipReadsWithTheManifestFrameCount) {
  if (!fs::is_directory(CorpusDir())) GTEST_SKIP() << CorpusDir() << " is absent";
  const std::map<std::string, int> manifest = ReadManifestFrames(CorpusDir() / "MANIFEST.tsv");
  ASSERT_FALSE(manifest.empty());

  std::map<std::string, Skeleton> skeletons;
  std::vector<fs::path> clips;
  for (const fs::directory_entry& entry : fs::directory_iterator(CorpusDir())) {
    if (entry.path().extension() == ".asf") {
      absl::StatusOr<Skeleton> skeleton = ReadAsfFile(entry.path().string());
      ASSERT_TRUE(skeleton.ok()) << skeleton.status();
      EXPECT_EQ(skeleton->channel_count(), 62) << entry.path();
      skeletons.emplace(entry.path().stem().string(), *std::move(skeleton));
    } else if (entry.path().extension() == ".amc") {
      clips.push_back(entry.path());
    }
  }
  ASSERT_TRUE(skeletons.count("07")) << "07.asf is the fallback skeleton";

  int crlf_clips = 0;
  long total_frames = 0;
  for (const fs::path& clip : clips) {
    SCOPED_TRACE(clip.filename().string());
    const std::string stem = clip.stem().string();
    auto skeleton = skeletons.find(stem.substr(0, stem.find('_')));
    if (skeleton == skeletons.end()) skeleton = skeletons.find("07");
    absl::StatusOr<Motion> motion = ReadAmcFile(clip.string(), skeleton->second);
    ASSERT_TRUE(motion.ok()) << motion.status();
    EXPECT_EQ(motion->channel_count, 62);
    auto expected = manifest.find(clip.filename().string());
    ASSERT_NE(expected, manifest.end()) << "not in MANIFEST.tsv";
    EXPECT_EQ(motion->frame_count(), expected->second);
    crlf_clips += HasCrlf(clip);
    total_frames += motion->frame_count();
  }
  EXPECT_FALSE(clips.empty());
  EXPECT_GT(crlf_clips, 0) << "the corpus should exercise CRLF clips";
  RecordProperty("clips", static_cast<int>(clips.size()));
  RecordProperty("crlf_clips", crlf_clips);
  RecordProperty("frames", static_cast<int>(total_frames));
}

}  // namespace
}  // namespace motionq
