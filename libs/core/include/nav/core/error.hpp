#pragma once
// The one exception type of tablenav: broken input and failed I/O. Expected outcomes (no path,
// collision ahead, bus stale) are status enums instead, and the control cycle never throws.

#include <stdexcept>
#include <string>

namespace nav {

/// Where in an input file something is; line and column are 1-based, 0 when unknown.
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;
};

/// "FILE:LINE:COL: error: MESSAGE", the form compilers use, so editors can jump to it.
std::string format_diagnostic(const SourceLocation& where, const std::string& message);

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
  Error(SourceLocation where, const std::string& message)
      : std::runtime_error(format_diagnostic(where, message)), where_(std::move(where)) {}
  const SourceLocation& where() const { return where_; }

 private:
  SourceLocation where_;
};

inline std::string format_diagnostic(const SourceLocation& where, const std::string& message) {
  std::string out = where.file.empty() ? std::string("<input>") : where.file;
  if (where.line > 0) {
    out += ':' + std::to_string(where.line);
    if (where.column > 0) out += ':' + std::to_string(where.column);
  }
  return out + ": error: " + message;
}

}  // namespace nav
