#pragma once
// A fresh, empty folder under the system temp folder for one test (or one suite), removed with
// everything in it at scope exit; AFRLIO_KEEP_TEST_OUTPUT set in the environment keeps it (to
// look at the images and run folders a test wrote). Shared by every test that writes files.
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace afrlio::test_support {

// Writes `content` to `file`, replacing it.
inline void write_file(const std::filesystem::path& file, const std::string& content) {
  std::ofstream(file, std::ios::binary) << content;
}

class TempDir {
 public:
  // afrlio-<tag>-<pid>-<n>: distinct for every instance, also between ctest's parallel processes.
  explicit TempDir(const std::string& tag = "test") {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            ("afrlio-" + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    if (std::getenv("AFRLIO_KEEP_TEST_OUTPUT") != nullptr) return;
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }

  // Writes `content` to the file `name` in the folder; returns its path.
  std::filesystem::path write(const std::string& name, const std::string& content) const {
    const std::filesystem::path file = path_ / name;
    write_file(file, content);
    return file;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace afrlio::test_support
