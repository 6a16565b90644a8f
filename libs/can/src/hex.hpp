#pragma once
// Hex digits for the ASCII formats (candump -L, SLCAN).

#include <cstdint>

namespace nav::can::detail {

inline char hex_digit(std::uint32_t v) { return "0123456789ABCDEF"[v & 0xF]; }

/// 0..15, or -1 for anything that is not a hex digit (either case).
inline int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

/// Parses exactly `n` hex digits; false if any is not a digit.
inline bool parse_hex(const char* s, int n, std::uint32_t& out) {
  std::uint32_t v = 0;
  for (int i = 0; i < n; ++i) {
    const int d = hex_value(s[i]);
    if (d < 0) return false;
    v = (v << 4) | static_cast<std::uint32_t>(d);
  }
  out = v;
  return true;
}

}  // namespace nav::can::detail
