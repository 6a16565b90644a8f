#pragma once
// Drives described in the YAML configuration (`protocol: mapped`): each wheel's setpoint,
// measured velocity, optional position, heartbeat and fault are signals (id, bit offset and
// size, type, endianness, scale) in frames of their own. No enable or idle handshake: such drives
// follow their setpoints, so idle() sends zero and enable() waits for feedback.

#include <array>
#include <cstdint>

#include "nav/can/drive_config.hpp"
#include "nav/can/wheel_drives.hpp"

namespace nav::can::mapped {

/// The raw (unscaled) value of `spec` in `frame`, sign-extended or reinterpreted per its type.
/// False when the frame has another id or is too short to hold the signal.
bool extract(const CanFrame& frame, const SignalSpec& spec, double& raw_value);

/// Physical value (raw × scale).
bool decode(const CanFrame& frame, const SignalSpec& spec, double& physical);

/// Writes physical / scale into the signal's bits (rounded and saturated to the type's range
/// for integers; non-finite values become 0). Other bits of the frame are kept.
void encode(CanFrame& frame, const SignalSpec& spec, double physical);

class MappedDrives final : public BusWheelDrives {
 public:
  /// Throws nav::Error if the configuration is not a mapped one.
  MappedDrives(Bus& bus, const DriveConfig& config);

  SendStatus send_velocity(double left_mm_s, double right_mm_s) noexcept override;
  EnableStatus enable(MonoTime now) noexcept override;
  SendStatus idle() noexcept override;
  bool is_host_frame(const CanFrame& frame) const noexcept override;
  /// The mapping has no clear-errors command: returns ok without sending.
  SendStatus clear_errors() noexcept override { return SendStatus::ok; }

 private:
  void handle_frame(const CanFrame& frame) noexcept override;

  DriveConfig config_;
  std::array<CanFrame, 2> templates_{};  ///< setpoint frames (one if both wheels share it)
  std::array<std::size_t, 2> frame_of_wheel_{};
  std::size_t frame_count_ = 0;
  std::array<double, 2> sign_{1.0, 1.0};
};

}  // namespace nav::can::mapped
