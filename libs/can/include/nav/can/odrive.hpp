#pragma once
// ODrive "CAN Simple": arbitration id = node << 5 | command, little-endian payloads, float32
// in turns (rev) and rev/s. Pure frame codecs (host and drive side, for the simulated drives)
// and OdriveDrives, the WheelDrives over a Bus.

#include <cstdint>

#include "nav/can/drive_config.hpp"
#include "nav/can/wheel_drives.hpp"

namespace nav::can::odrive {

enum class Command : std::uint32_t {
  heartbeat = 0x01,
  estop = 0x02,
  set_axis_state = 0x07,
  get_encoder_estimates = 0x09,
  set_controller_mode = 0x0B,
  set_input_vel = 0x0D,
  clear_errors = 0x18,
};

enum class AxisState : std::uint32_t {
  undefined = 0,
  idle = 1,
  startup_sequence = 2,
  full_calibration_sequence = 3,
  motor_calibration = 4,
  encoder_index_search = 6,
  encoder_offset_calibration = 7,
  closed_loop_control = 8,
};

enum class ControlMode : std::uint32_t { voltage = 0, torque = 1, velocity = 2, position = 3 };
enum class InputMode : std::uint32_t { inactive = 0, passthrough = 1, vel_ramp = 2 };

constexpr int kMaxNode = 63;  ///< 6 bits of node id in an 11-bit identifier

constexpr std::uint32_t arbitration_id(int node, Command cmd) {
  return (static_cast<std::uint32_t>(node) << 5) | static_cast<std::uint32_t>(cmd);
}
constexpr int node_of(std::uint32_t id) { return static_cast<int>(id >> 5); }
constexpr std::uint32_t command_of(std::uint32_t id) { return id & 0x1F; }

// Host → drive.
CanFrame set_input_vel(int node, float vel_rev_s, float torque_ff_nm = 0.0f);
CanFrame set_axis_state(int node, AxisState state);
CanFrame set_controller_mode(int node, ControlMode control, InputMode input);
CanFrame clear_errors(int node);
CanFrame request_encoder_estimates(int node);  ///< RTR, dlc 8

struct Heartbeat {
  std::uint32_t axis_error = 0;
  AxisState axis_state = AxisState::undefined;
  std::uint8_t procedure_result = 0;  ///< firmware 0.6 (0.5: motor error flag)
  bool trajectory_done = false;
};

struct EncoderEstimates {
  float pos_rev = 0.0f;
  float vel_rev_s = 0.0f;
};

// Drive → host. Return false for a frame of another command, node, or a short payload.
bool decode_heartbeat(const CanFrame& frame, Heartbeat& out);
/// Also false when either float is NaN or infinite: not a measurement (the odometry goes stale).
bool decode_encoder_estimates(const CanFrame& frame, EncoderEstimates& out);
CanFrame heartbeat_frame(int node, const Heartbeat& hb);
CanFrame encoder_estimates_frame(int node, const EncoderEstimates& est);

// Drive side decoding of host commands (for simulated drives).
bool decode_set_input_vel(const CanFrame& frame, float& vel_rev_s, float& torque_ff_nm);
bool decode_set_axis_state(const CanFrame& frame, AxisState& state);
bool decode_set_controller_mode(const CanFrame& frame, ControlMode& control, InputMode& input);

/// Two ODrive axes (left, right) over a bus.
class OdriveDrives final : public BusWheelDrives {
 public:
  /// Throws nav::Error if the config's nodes are out of range or equal.
  OdriveDrives(Bus& bus, const DriveConfig& config);

  SendStatus send_velocity(double left_mm_s, double right_mm_s) noexcept override;
  EnableStatus enable(MonoTime now) noexcept override;
  SendStatus idle() noexcept override;
  bool is_host_frame(const CanFrame& frame) const noexcept override;
  SendStatus clear_errors() noexcept override;

  const Heartbeat& last_heartbeat(Wheel w) const { return heartbeats_[index(w)]; }

 private:
  void handle_frame(const CanFrame& frame) noexcept override;

  DriveConfig config_;
  std::array<WheelScale, 2> scales_{};
  std::array<Heartbeat, 2> heartbeats_{};
  bool enable_requested_ = false;
  MonoTime last_enable_request_{};
};

}  // namespace nav::can::odrive
