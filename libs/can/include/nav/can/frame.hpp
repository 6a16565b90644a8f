#pragma once
// A classic CAN 2.0 frame as every backend and protocol sees it, timestamped on the monotonic
// clock so ages (stale odometry, watchdogs) never jump with the wall clock.

#include <array>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string>

#include "nav/drive/time.hpp"

namespace nav::can {

// The drive layer's monotonic time (nav/drive/time.hpp), spelled here as the CAN side uses it.
using drive::Duration;
using drive::from_seconds;
using drive::MonoClock;
using drive::MonoTime;
using drive::seconds;

constexpr std::uint32_t kStandardIdMask = 0x7FF;
constexpr std::uint32_t kExtendedIdMask = 0x1FFFFFFF;
constexpr std::size_t kMaxDlc = 8;

struct CanFrame {
  std::uint32_t id = 0;   ///< 11-bit or 29-bit identifier, without flag bits
  bool extended = false;  ///< 29-bit identifier
  bool rtr = false;       ///< remote request: dlc is the requested length, no data
  std::uint8_t dlc = 0;   ///< 0..8
  std::array<std::uint8_t, kMaxDlc> data{};
  MonoTime time{};  ///< reception (or send) time on the monotonic clock

  friend bool operator==(const CanFrame& a, const CanFrame& b) {
    if (a.id != b.id || a.extended != b.extended || a.rtr != b.rtr || a.dlc != b.dlc) return false;
    if (a.rtr) return true;
    for (std::size_t i = 0; i < a.dlc && i < kMaxDlc; ++i) {
      if (a.data[i] != b.data[i]) return false;
    }
    return true;
  }
};

/// True when id fits its width and dlc is 0..8.
bool is_valid(const CanFrame& frame);

/// Builds a data frame; `bytes` beyond 8 are ignored.
CanFrame make_frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes,
                    bool extended = false);

/// can-utils "compact" form used by candump -L and cansend: `02D#0000204000000000`,
/// `12345678#11`, `123#R`, `123#R4`. Allocates: for tests, logs and messages only.
std::string to_string(const CanFrame& frame);

/// Writes the compact form into `out` (at least 32 bytes); returns its length. No allocation.
std::size_t format_compact(const CanFrame& frame, char* out);

/// Parses the compact form (upper- or lowercase hex, '.' separators between bytes allowed, as
/// cansend does). Returns false on anything malformed.
bool parse_compact(const char* text, std::size_t length, CanFrame& out);

}  // namespace nav::can
