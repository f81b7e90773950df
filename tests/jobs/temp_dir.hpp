// A fresh, empty folder under the build's test-output folder, per test.
#pragma once

#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

namespace porodem::testing {

inline std::string fresh_dir(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string leaf = name;
  if (info) leaf += std::string("-") + info->test_suite_name() + "-" + info->name();
  leaf += "-" + std::to_string(::getpid());
  const auto dir = std::filesystem::path(PORODEM_TEST_OUTPUT) / leaf;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace porodem::testing
