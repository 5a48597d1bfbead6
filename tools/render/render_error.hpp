#pragma once
#include <stdexcept>

namespace afrlio::tools {

// A run folder that cannot be drawn: a missing or malformed file. what() is one sentence that
// names the file (and line and column where there is one). `afrlio render` exits 2 on it.
class RenderInputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace afrlio::tools
