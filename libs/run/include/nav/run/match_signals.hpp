#pragma once
// The match's hardware inputs on nav-run's CAN bus (docs/service.md): a start frame (the
// pull-cord's board) and an emergency-stop frame, each configured as `ID#DATA` in cansend's
// syntax (hex identifier, 8 digits for a 29-bit one; DATA, hex bytes, the prefix a frame's data
// must start with; `ID#` matches any data). MatchSignalBus wraps the bus the drives poll, takes
// those frames out and latches what they mean for the loop to read each cycle. No allocation.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "nav/can/bus.hpp"

namespace nav::run {

struct FrameMatch {
  std::uint32_t id = 0;
  bool extended = false;
  std::array<std::uint8_t, 8> data{};
  std::size_t data_size = 0;  ///< the prefix the data must start with
  bool matches(const can::CanFrame& frame) const noexcept;
};

/// "123#", "123#01", "18FF0010#AA55" (cansend's syntax). Throws nav::Error naming `what`.
FrameMatch parse_frame_match(const std::string& text, const std::string& what);

/// What the loop reads each cycle (null: no such input).
class MatchSignals {
 public:
  virtual ~MatchSignals() = default;
  /// The start signal arrived since the last call.
  virtual bool take_start() noexcept = 0;
  /// The emergency-stop input has been seen (latched).
  virtual bool estop() const noexcept = 0;
};

class MatchSignalBus final : public can::Bus, public MatchSignals {
 public:
  /// `inner` must outlive the wrapper.
  MatchSignalBus(can::Bus& inner, std::optional<FrameMatch> start,
                 std::optional<FrameMatch> estop) noexcept
      : inner_(inner), start_(start), estop_(estop) {}
  can::SendStatus try_send(const can::CanFrame& frame) noexcept override {
    return inner_.try_send(frame);
  }
  void poll(can::Duration timeout, can::RxBatch& out) noexcept override;
  int fd() const noexcept override { return inner_.fd(); }
  const std::string& name() const noexcept override { return inner_.name(); }

  bool take_start() noexcept override {
    const bool s = start_seen_;
    start_seen_ = false;
    return s;
  }
  bool estop() const noexcept override { return estop_seen_; }

 private:
  can::Bus& inner_;
  std::optional<FrameMatch> start_, estop_;
  bool start_seen_ = false, estop_seen_ = false;
};

}  // namespace nav::run
