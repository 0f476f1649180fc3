#pragma once
// Where tests find data. The real BotLab data lives outside the repository, in
// ../shared/data (override with BOTLAB_SHARED_DATA); tests that need it skip when it is absent.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace botlab::test {

inline std::filesystem::path shared_data_dir() {
  if (const char* env = std::getenv("BOTLAB_SHARED_DATA")) return env;
  return BOTLAB_SHARED_DATA_DIR;
}

inline std::filesystem::path botlab_data(const std::string& relative) {
  return shared_data_dir() / "botlab" / relative;
}

inline std::filesystem::path source_dir() { return BOTLAB_SOURCE_DIR; }

// A fresh directory for one test's outputs, removed first if it exists. The process id keeps
// two test runs at once (two build trees on one machine) out of each other's way.
inline std::filesystem::path scratch_dir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() /
             ("botlab_test_" + name + "_" + std::to_string(static_cast<long>(::getpid())));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace botlab::test

// Skips the current test with a clear message when the shared BotLab data is missing.
#define BOTLAB_REQUIRE_SHARED_DATA()                                                      \
  do {                                                                                    \
    if (!std::filesystem::exists(::botlab::test::botlab_data(""))) {                      \
      GTEST_SKIP() << "real BotLab data not found at " << ::botlab::test::botlab_data("") \
                   << " (set BOTLAB_SHARED_DATA to the folder holding botlab/)";          \
    }                                                                                     \
  } while (0)
