#pragma once
// Helpers shared by the test programs.

#include <cstdlib>
#include <string>

namespace nav::test {

/// Randomized tests run `count` cases by default and ten times as many when the environment
/// sets NAV_LONG_TESTS=1 (the opt-in long run the acceptance counts refer to).
inline int scaled(int count) {
  const char* env = std::getenv("NAV_LONG_TESTS");
  return (env != nullptr && std::string(env) == "1") ? count * 10 : count;
}

/// Absolute path of a file in the source tree (maps/, tests/fixtures/ ...).
inline std::string source_path(const std::string& relative) {
  return std::string(NAV_SOURCE_DIR) + "/" + relative;
}

}  // namespace nav::test
