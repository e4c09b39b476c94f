#include "tests/storage/store_test_util.h"

#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "gtest/gtest.h"
#include "storage/internal/sqlite.h"

namespace motionq::storage::testing {

ActiveStore::ActiveStore() {
  auto opened = MotionStore::Open(dir.File("motion.db"));
  EXPECT_TRUE(opened.ok()) << opened.status();
  store = std::move(*opened);
  skeleton_id = store->PutSkeleton(MakeSkeleton("s"))->id;
  version = *store->AddCodebook("cb");
  EXPECT_TRUE(store->ActivateCodebook(version, {}).ok());
}

void TestClip::QuantizeUnder(std::int64_t version, std::uint32_t salt) {
  codebook_version = version;
  quantization = MakeQuantization(features, salt);
}

NewClip TestClip::ToNewClip() const {
  NewClip clip;
  clip.metadata = metadata;
  auto encoded = EncodeAmc(amc, /*compress=*/true);
  EXPECT_TRUE(encoded.ok()) << encoded.status();
  if (encoded.ok()) clip.amc = *std::move(encoded);
  clip.features = features;
  clip.window_seconds = window_seconds;
  clip.stride_seconds = stride_seconds;
  clip.codebook_version = codebook_version;
  clip.quantization = quantization;
  return clip;
}

TestClip MakeTestClip(const std::string& name, std::int64_t skeleton_id, std::uint32_t seed,
                      int windows, int amc_kib) {
  std::mt19937 rng(seed ^ static_cast<std::uint32_t>(std::hash<std::string>{}(name)));
  std::uniform_real_distribution<double> angle(-180.0, 180.0);
  TestClip clip;
  std::ostringstream amc;
  amc << ":FULLY-SPECIFIED\n:DEGREES\n";
  for (int frame = 1; amc.tellp() < amc_kib * 1024; ++frame) {
    amc << frame << "\nroot " << angle(rng) << ' ' << angle(rng) << ' ' << angle(rng) << "\n";
    amc << "lfemur " << angle(rng) << ' ' << angle(rng) << ' ' << angle(rng) << "\n";
  }
  clip.amc = amc.str();
  clip.metadata.name = name;
  clip.metadata.subject = "subject-" + std::to_string(seed % 3);
  clip.metadata.label = seed % 2 == 0 ? "walk" : "run";
  clip.metadata.tags = {{"session", std::to_string(seed % 4)}, {"source", "synthetic"}};
  clip.metadata.fps = 120;
  clip.metadata.frame_count = (windows - 1) * 15 + 60;
  clip.metadata.skeleton_id = skeleton_id;
  clip.features.resize(windows, 3);
  std::uniform_real_distribution<double> singular(0.0, 50.0);
  for (int i = 0; i < windows; ++i) {
    for (int j = 0; j < 3; ++j) clip.features(i, j) = singular(rng);
  }
  return clip;
}

Quantization MakeQuantization(const FeatureMatrix& features, std::uint32_t salt) {
  Quantization q;
  q.histogram.fill(0);
  const auto windows = static_cast<std::uint32_t>(features.rows());
  std::uint32_t covered = 0;
  for (std::uint32_t run = 0; covered < windows; ++run) {
    std::uint32_t length = std::min<std::uint32_t>(1 + (run + salt) % 5, windows - covered);
    auto symbol = static_cast<Symbol>((run * 3 + salt) % kSymbolCount);
    q.runs.push_back({symbol, length});
    q.histogram[static_cast<int>(symbol)] += static_cast<double>(length) / windows;
    covered += length;
  }
  return q;
}

NewSkeleton MakeSkeleton(const std::string& name) {
  return NewSkeleton{name, ":version 1.10\n:name " + name + "\n:root\n   order TX TY TZ RX RY RZ\n",
                     "root:tx,ty,tz,rx,ry,rz;lowerback:rx,ry,rz"};
}

std::int64_t CountRows(const std::string& db_path, const std::string& table) {
  auto connection =
      internal::Connection::Open(db_path, internal::Connection::Mode::kReadWriteCreate, 5000);
  EXPECT_TRUE(connection.ok()) << connection.status();
  if (!connection.ok()) return -1;
  auto count = (*connection)->QueryInt64("SELECT count(*) FROM " + table);
  EXPECT_TRUE(count.ok()) << count.status();
  return count.ok() ? *count : -1;
}

}  // namespace motionq::storage::testing
