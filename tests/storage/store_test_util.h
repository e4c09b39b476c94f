// Helpers shared by the storage tests: synthetic clips and raw SQL peeks.
#ifndef MOTIONQ_TESTS_STORAGE_STORE_TEST_UTIL_H_
#define MOTIONQ_TESTS_STORAGE_STORE_TEST_UTIL_H_

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "storage/motion_store.h"
#include "tests/testing/files.h"
#include "tests/testing/temp_dir.h"

namespace motionq::storage::testing {

using ::motionq::testing::ReadFileOrFail;
using ::motionq::testing::TempDir;
using ::motionq::testing::WriteFileOrFail;

// A clip whose every byte derives from (name, seed), so a reader can rebuild what the writer
// meant to store and compare.
struct TestClip {
  std::string amc;  // AMC-looking text, about `amc_kib` KiB
  ClipMetadata metadata;
  FeatureMatrix features;
  double window_seconds = 0.5;
  double stride_seconds = 0.125;
  std::int64_t codebook_version = 0;
  std::optional<Quantization> quantization;

  // Puts MakeQuantization(features, salt) under `version` into the two fields above.
  void QuantizeUnder(std::int64_t version, std::uint32_t salt);
  NewClip ToNewClip() const;  // views `amc`: keep the TestClip alive while it is used
};

TestClip MakeTestClip(const std::string& name, std::int64_t skeleton_id, std::uint32_t seed,
                      int windows = 20, int amc_kib = 8);

// Deterministic runs over `features.rows()` windows and the histogram they imply.
Quantization MakeQuantization(const FeatureMatrix& features, std::uint32_t salt);

NewSkeleton MakeSkeleton(const std::string& name);

// A store in a fresh folder (file motion.db) with one skeleton and an active codebook, ready
// for clips.
struct ActiveStore {
  ActiveStore();
  TempDir dir;
  std::unique_ptr<MotionStore> store;
  std::int64_t skeleton_id = 0;
  std::int64_t version = 0;
};

// Row count of `table` read through a separate raw SQLite connection.
std::int64_t CountRows(const std::string& db_path, const std::string& table);

}  // namespace motionq::storage::testing

#endif  // MOTIONQ_TESTS_STORAGE_STORE_TEST_UTIL_H_
