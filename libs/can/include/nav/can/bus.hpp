#pragma once
// The one bus interface every backend implements (socketcan, slcan, udp, log, sim) and every
// drive protocol uses. Per-cycle calls (try_send, poll) never throw and never allocate: the
// caller owns a reusable RxBatch.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "nav/can/frame.hpp"
#include "nav/drive/wheel_drives.hpp"

namespace nav::can {

/// Result of a non-blocking send (the drive layer's, nav/drive/wheel_drives.hpp).
using drive::SendStatus;
using drive::to_string;

/// What, besides frames, a poll can report.
enum class BusEventKind : int {
  error_frame = 0,      ///< a CAN error frame (detail: SocketCAN error class bits)
  error_warning = 1,    ///< error counters reached the warning level
  error_passive = 2,    ///< the controller went error passive
  bus_off = 3,          ///< the controller is bus-off: nothing can be sent
  restarted = 4,        ///< the controller restarted after bus-off
  adapter_status = 5,   ///< SLCAN `F` status reply (detail: the flag byte)
  rx_overflow = 6,      ///< frames were lost before we read them (detail: how many if known)
  malformed_input = 7,  ///< the backend dropped undecodable input (detail: backend reason code)
  adapter_error = 8,    ///< the adapter rejected a command (SLCAN BELL)
  end_of_log = 9,       ///< log replay reached the end of the file
  device_lost = 10,     ///< the device or socket failed or hung up (adapter unplugged)
  sequence_gap = 11,    ///< cannelloni sequence numbers skipped (detail: datagrams missing)
};
const char* to_string(BusEventKind kind);

/// `malformed_input` detail codes, one numbering for every backend (malformed_reason() gives
/// the text): 1..11 cannelloni (CannelloniStatus), 100 a datagram from another host, 200..
/// SLCAN line errors.
namespace malformed {
constexpr std::uint32_t udp_foreign_sender = 100;
constexpr std::uint32_t slcan_base = 200;  ///< + the SLCAN reason index (slcan.cpp)
}  // namespace malformed

/// The text of a `malformed_input` detail code (a static string).
const char* malformed_reason(std::uint32_t detail);

struct BusEvent {
  BusEventKind kind = BusEventKind::error_frame;
  std::uint32_t detail = 0;
  MonoTime time{};
};

/// Caller-owned, reused buffer filled by Bus::poll. Fixed capacity: a poll returns at most
/// kMaxFrames frames; what is left stays queued in the backend for the next poll.
struct RxBatch {
  static constexpr std::size_t kMaxFrames = 64;
  static constexpr std::size_t kMaxEvents = 16;
  std::array<CanFrame, kMaxFrames> frames{};
  std::size_t frame_count = 0;
  std::array<BusEvent, kMaxEvents> events{};
  std::size_t event_count = 0;
  /// The backend stopped early to keep room for events (a burst of bad input): poll again
  /// at once, or good frames queued behind the burst wait a cycle (and go stale).
  bool more = false;

  void clear() {
    frame_count = 0;
    event_count = 0;
    more = false;
  }
  bool push_frame(const CanFrame& f) {
    if (frame_count == kMaxFrames) return false;
    frames[frame_count++] = f;
    return true;
  }
  bool push_event(BusEventKind kind, std::uint32_t detail, MonoTime time) {
    if (event_count == kMaxEvents) return false;
    events[event_count++] = BusEvent{kind, detail, time};
    return true;
  }
  bool full() const { return frame_count == kMaxFrames; }
};

class Bus {
 public:
  virtual ~Bus() = default;
  Bus() = default;
  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;

  /// Queues one frame without blocking.
  virtual SendStatus try_send(const CanFrame& frame) noexcept = 0;

  /// Clears `out`, then waits at most `timeout` for input and returns everything already
  /// available (up to the batch capacity). A zero timeout only collects what is pending.
  virtual void poll(Duration timeout, RxBatch& out) noexcept = 0;

  /// A descriptor that becomes readable when poll() has something; -1 if the backend has none.
  virtual int fd() const noexcept = 0;

  /// Interface name for logs (`can0`, `slcan0`, `udp0`, `sim0`).
  virtual const std::string& name() const noexcept = 0;
};

}  // namespace nav::can
