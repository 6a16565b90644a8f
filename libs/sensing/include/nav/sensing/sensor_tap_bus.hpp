#pragma once
// Sensor frames on nav-run's bus reach the drives' poll (BusWheelDrives reads every frame), so
// they are taken out on the way: SensorTapBus wraps the real bus, and each poll() decodes the
// frames the sensors file names (CanSensorCodec) into a fixed inbox and passes only the other
// frames (and every bus event) on. The drives then poll the tap instead of the bus; the loop
// takes the messages each cycle. No allocation, no exceptions.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "nav/can/bus.hpp"
#include "nav/sensing/can_codec.hpp"
#include "nav/sensing/messages.hpp"

namespace nav::sensing {

class SensorTapBus final : public can::Bus {
 public:
  static constexpr std::size_t kInbox = 32;

  /// Both must outlive the tap.
  SensorTapBus(can::Bus& inner, CanSensorCodec& codec) noexcept : inner_(inner), codec_(codec) {}

  can::SendStatus try_send(const can::CanFrame& frame) noexcept override {
    return inner_.try_send(frame);
  }
  void poll(can::Duration timeout, can::RxBatch& out) noexcept override;
  int fd() const noexcept override { return inner_.fd(); }
  const std::string& name() const noexcept override { return inner_.name(); }

  /// Moves up to out.size() decoded messages (oldest first) into `out`; returns how many.
  std::size_t take(std::span<Message> out) noexcept;
  /// Decoded messages lost because the inbox was full (take() not called often enough).
  std::uint64_t overflowed() const noexcept { return overflowed_; }

 private:
  can::Bus& inner_;
  CanSensorCodec& codec_;
  std::array<Message, kInbox> inbox_{};
  std::size_t head_ = 0, count_ = 0;
  std::uint64_t overflowed_ = 0;
};

}  // namespace nav::sensing
