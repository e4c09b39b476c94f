// Files for tests: the shipped sample data (tests/data) and whole files read or written with
// GoogleTest failures instead of statuses. Thread-safe.
#ifndef MOTIONQ_TESTS_TESTING_FILES_H_
#define MOTIONQ_TESTS_TESTING_FILES_H_

#include <filesystem>
#include <string>
#include <string_view>

namespace motionq::testing {

// tests/data/<name>.
std::string TestDataPath(std::string_view name);
// The bytes of tests/data/<name>; a test failure (and "") when it cannot be read.
std::string ReadTestData(std::string_view name);

// The bytes of a file; a test failure (and "") when it cannot be read.
std::string ReadFileOrFail(const std::filesystem::path& path);
// Replaces the file's bytes; a test failure when it cannot be written. With `mode` >= 0 the
// file's permissions become `mode`.
void WriteFileOrFail(const std::filesystem::path& path, std::string_view bytes, int mode = -1);

}  // namespace motionq::testing

#endif  // MOTIONQ_TESTS_TESTING_FILES_H_
