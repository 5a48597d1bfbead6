#pragma once
// What the tests that drive the real `afrlio` binary share: a shell command's exit status and a
// file's whole content.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace afrlio::test_support {

// The exit status of `command` run by the shell; -1 if it did not exit normally.
inline int shell_status(const std::string& command) {
  const int raw = std::system(command.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

// The file's bytes; empty if it cannot be read.
inline std::string read_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace afrlio::test_support
