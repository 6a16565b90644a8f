#pragma once
// The drive protocols' common base over a CAN bus: BusWheelDrives implements the drive layer's
// WheelDrives seam (nav/drive/wheel_drives.hpp) on a Bus, folding bus events into the link
// health the supervisor reads, and adds what only a bus has: its descriptor for an event loop
// and the test that tells the host's own frames in a recorded log. make_wheel_drives picks the
// protocol a drive configuration names.

#include <memory>

#include "nav/can/bus.hpp"
#include "nav/drive/wheel_drives.hpp"

namespace nav::can {

struct DriveConfig;

// The drive layer's vocabulary, as the protocols spell it.
using drive::AxisStatus;
using drive::BusHealth;
using drive::DrivesFeedback;
using drive::EnableStatus;
using drive::index;
using drive::Wheel;
using drive::WheelFeedback;
using drive::worse;

/// Base for protocols over a Bus: owns the receive batch, folds bus events into BusHealth and
/// hands each frame to handle_frame().
class BusWheelDrives : public drive::WheelDrives {
 public:
  explicit BusWheelDrives(Bus& bus) : bus_(bus) {}
  void poll(Duration timeout) noexcept override;
  const DrivesFeedback& feedback() const noexcept override { return feedback_; }

  /// The bus descriptor, for an outer event loop (-1 if none).
  int fd() const noexcept { return bus_.fd(); }

  /// True for a frame this (host) side sends: setpoints, state requests, NMT, SDO requests.
  /// A replay of a recorded log tells the recorded run's own commands from the drives' traffic
  /// by it, and so finds the cycle boundaries.
  virtual bool is_host_frame(const CanFrame& frame) const noexcept = 0;

 protected:
  virtual void handle_frame(const CanFrame& frame) noexcept = 0;
  SendStatus send(const CanFrame& frame) noexcept;
  WheelFeedback& wheel(std::size_t i) { return feedback_.wheels[i]; }

  Bus& bus_;
  DrivesFeedback feedback_{};

 private:
  RxBatch batch_{};
};

/// The protocol the configuration names, over `bus` (which must outlive it). Throws nav::Error
/// for an invalid configuration.
std::unique_ptr<BusWheelDrives> make_wheel_drives(Bus& bus, const DriveConfig& config);

}  // namespace nav::can
