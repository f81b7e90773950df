// A fresh, empty folder under the build's test-output folder, per test, and the content of a
// file the code under test wrote there.
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

namespace porodem::testing {

inline std::string fresh_dir(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  // Appended piece by piece: GCC 12 at -O3 warns (-Wrestrict, a false positive in
  // char_traits) on `"-" + std::string&&`.
  std::string leaf = name;
  if (info) {
    leaf += '-';
    leaf += info->test_suite_name();
    leaf += '-';
    leaf += info->name();
  }
  leaf += '-';
  leaf += std::to_string(::getpid());
  const auto dir = std::filesystem::path(PORODEM_TEST_OUTPUT) / leaf;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

// A file's bytes as they are ("" when it cannot be read).
inline std::string file_contents(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace porodem::testing
