// A fresh folder for one test, under the system temp dir; removed with everything in it on
// destruction. Failures to make it are GoogleTest failures. Not thread-safe.
#ifndef MOTIONQ_TESTS_TESTING_TEMP_DIR_H_
#define MOTIONQ_TESTS_TESTING_TEMP_DIR_H_

#include <filesystem>
#include <string>
#include <string_view>

namespace motionq::testing {

class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  // path() / name, as a string.
  std::string File(std::string_view name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace motionq::testing

#endif  // MOTIONQ_TESTS_TESTING_TEMP_DIR_H_
