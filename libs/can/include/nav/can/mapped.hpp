#pragma once
// Drives described in the YAML configuration (`protocol: mapped`): each wheel's setpoint,
// measured velocity, optional position, heartbeat and fault are signals (id, bit offset and
// size, type, endianness, scale) in frames of their own. No enable or idle handshake: such drives
// follow their setpoints, so idle() sends zero and enable() waits for feedback.

#include <array>
#include <cstdint>

#include "nav/can/bus.hpp"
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

/// The drive side of a mapping, for simulated drives (nav-sim, tests): reads each wheel's
/// setpoint with decode() and sends the feedback frames (velocity, position, fault, heartbeat;
/// signals sharing an id go out in one frame, both wheels' alike) with encode(), each frame at
/// the shortest period_s of its signals (a frame with none follows its wheel's velocity). A
/// command watchdog zeroes a wheel whose setpoints stop for watchdog_s, until the next one.
/// Physical units at the wheel, + forward (the configured sign is applied as the host does).
class SimulatedDrives {
 public:
  /// Throws nav::Error if the configuration is not a mapped one.
  SimulatedDrives(const DriveConfig& config, double watchdog_s);

  /// Applies one received frame; returns a bit mask of the wheels whose setpoint it carried
  /// (1 left, 2 right).
  unsigned handle(const CanFrame& frame, MonoTime now) noexcept;
  /// The watchdog, then the feedback frames that are due.
  void update(MonoTime now, Bus& bus) noexcept;

  /// The commanded wheel speed: 0 before the first setpoint and after the watchdog.
  double setpoint_mm_s(Wheel w) const noexcept {
    return wheels_[index(w)].commanded ? wheels_[index(w)].setpoint_mm_s : 0.0;
  }
  void set_measured(Wheel w, double position_mm, double velocity_mm_s) noexcept {
    wheels_[index(w)].position_mm = position_mm;
    wheels_[index(w)].velocity_mm_s = velocity_mm_s;
  }
  /// The raw value of the wheel's fault signal (0: no fault); without one, nothing is sent.
  void set_fault(Wheel w, std::uint32_t code) noexcept { wheels_[index(w)].fault = code; }
  /// A setpoint arrived and the watchdog has not expired since.
  bool commanded(Wheel w) const noexcept { return wheels_[index(w)].commanded; }
  bool watchdog_tripped(Wheel w) const noexcept { return wheels_[index(w)].tripped; }
  MonoTime last_setpoint(Wheel w) const noexcept { return wheels_[index(w)].last_setpoint; }
  std::uint32_t fault(Wheel w) const noexcept { return wheels_[index(w)].fault; }
  bool silent = false;  ///< stop transmitting

 private:
  struct WheelState {
    double setpoint_mm_s = 0.0;
    double position_mm = 0.0;
    double velocity_mm_s = 0.0;
    std::uint32_t fault = 0;
    bool commanded = false;
    bool tripped = false;
    MonoTime last_setpoint{};
  };
  enum class Kind : int { velocity, position, fault, heartbeat };
  struct Signal {
    std::size_t wheel = 0;
    Kind kind = Kind::velocity;
  };
  static constexpr std::size_t kMaxFrames = 8;  ///< 2 wheels × 4 feedback signals
  struct TxFrame {
    CanFrame frame;
    double period_s = 0.0;
    MonoTime next{};
    std::array<Signal, kMaxFrames> signals{};
    std::size_t signal_count = 0;
  };
  const SignalSpec& spec(const Signal& s) const;

  DriveConfig config_;
  double watchdog_s_;
  std::array<double, 2> sign_{1.0, 1.0};
  std::array<WheelState, 2> wheels_{};
  std::array<TxFrame, kMaxFrames> tx_{};
  std::size_t tx_count_ = 0;
  bool started_ = false;
};

}  // namespace nav::can::mapped
