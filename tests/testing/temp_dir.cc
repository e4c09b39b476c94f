#include "tests/testing/temp_dir.h"

#include <gtest/gtest.h>
#include <stdlib.h>

namespace motionq::testing {

TempDir::TempDir() {
  std::string pattern = (std::filesystem::temp_directory_path() / "motionq-test-XXXXXX").string();
  if (mkdtemp(pattern.data()) == nullptr) ADD_FAILURE() << "mkdtemp " << pattern << " failed";
  path_ = pattern;
}

TempDir::~TempDir() {
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

}  // namespace motionq::testing
