#pragma once
// Fault injection for tests and soak runs: wraps a bus and, seeded, drops, duplicates, delays
// (in order) and corrupts frames in each direction, and plays scripted faults: bus-off
// (sends fail with bus_off, a bus_off event; later a restart) and frames of one id that stop
// arriving (a drive whose heartbeat stops). A dropped or held send reports ok, like a frame lost
// or late on the wire. Per-cycle calls neither throw nor allocate; not thread-safe.

#include <array>
#include <cstdint>
#include <functional>

#include "nav/can/bus.hpp"

namespace nav::can {

/// Fractions 0..1 of the frames of one direction that each fault hits (independent draws).
struct FaultRates {
  double drop = 0.0;
  double duplicate = 0.0;  ///< delivered twice, back to back
  /// Held back 0..max_delay_s, the frames after it waiting behind it (in order). A received
  /// frame is late from its stamp (when it was on the wire) and arrives stamped late; a sent one
  /// goes out at the wrapper's first call after its time (the next cycle's poll or send).
  double delay = 0.0;
  double max_delay_s = 0.0;
  double corrupt = 0.0;  ///< one random bit of the identifier or the payload flipped
};

struct FaultOptions {
  FaultRates sent;      ///< frames we send
  FaultRates received;  ///< frames we receive
  std::uint64_t seed = 1;
  /// Time for delays and the stamps of delayed frames; empty: the monotonic clock.
  std::function<MonoTime()> clock{};
};

struct FaultCounts {
  std::uint64_t dropped = 0, duplicated = 0, delayed = 0, corrupted = 0, blocked = 0;
};

class FaultyBus final : public Bus {
 public:
  FaultyBus(Bus& inner, FaultOptions options);

  SendStatus try_send(const CanFrame& frame) noexcept override;
  void poll(Duration timeout, RxBatch& out) noexcept override;
  int fd() const noexcept override { return inner_.fd(); }
  const std::string& name() const noexcept override { return inner_.name(); }

  /// true: from now on sends fail with bus_off and the next poll reports a bus_off event;
  /// false: the controller restarted (a restarted event), sends go through again.
  void set_bus_off(bool off) noexcept;
  /// Received frames whose identifier matches (id & mask) == (match & mask) are dropped from
  /// now on (blocked) or again delivered (unblocked). One block at a time.
  void block_received(std::uint32_t match, std::uint32_t mask = kStandardIdMask) noexcept;
  void unblock_received() noexcept { blocking_ = false; }

  const FaultCounts& counts() const { return counts_; }
  void set_rates(const FaultRates& sent, const FaultRates& received) noexcept {
    options_.sent = sent;
    options_.received = received;
  }

 private:
  struct Held {
    CanFrame frame;
    MonoTime due;
  };
  static constexpr std::size_t kMaxHeld = 256;

  MonoTime now() const { return options_.clock ? options_.clock() : MonoClock::now(); }
  double uniform() noexcept;
  bool hit(double fraction) noexcept { return fraction > 0.0 && uniform() < fraction; }
  void corrupt(CanFrame& f) noexcept;
  void send_due(MonoTime t) noexcept;

  Bus& inner_;
  FaultOptions options_;
  std::uint64_t state_;
  FaultCounts counts_;
  bool bus_off_ = false;
  bool bus_off_pending_ = false, restart_pending_ = false;
  bool blocking_ = false;
  std::uint32_t block_match_ = 0, block_mask_ = 0;
  std::array<Held, kMaxHeld> held_sent_{}, held_received_{};
  std::size_t held_sent_count_ = 0, held_received_count_ = 0;
};

}  // namespace nav::can
