#pragma once
// Drive configuration, `tablenav-drives/1` YAML (see docs/can.md): protocol, wheel size and
// gearing, node ids and signs, protocol rates, safety limits. Loading validates everything and
// reports `FILE:LINE:COL: error: …` like the map loader.

#include <array>
#include <cstdint>
#include <string>

#include "nav/can/wheel_drives.hpp"
#include "nav/drive/supervisor.hpp"

namespace nav::can {

enum class DriveProtocolKind : int { odrive = 0, cia402 = 1, mapped = 2 };
const char* to_string(DriveProtocolKind kind);

struct WheelGeometry {
  double diameter_mm = 0.0;  ///< wheel diameter (circumference = pi * diameter)
  double gear_ratio = 1.0;   ///< motor revolutions per wheel revolution
};

struct WheelDriveConfig {
  int node = 0;  ///< CAN node id (ODrive 0..63, CiA 402 1..127)
  int sign = 1;  ///< +1 or -1: mirrored motors turn the other way for "forward"
};

/// Converts between wheel surface units (mm, mm/s, + forward) and motor units (rev, rev/s).
struct WheelScale {
  double mm_per_motor_rev = 1.0;  ///< signed: includes the wheel's sign
  double to_motor_rev_s(double wheel_mm_s) const { return wheel_mm_s / mm_per_motor_rev; }
  double to_wheel_mm_s(double motor_rev_s) const { return motor_rev_s * mm_per_motor_rev; }
  double to_wheel_mm(double motor_rev) const { return motor_rev * mm_per_motor_rev; }
};
WheelScale make_wheel_scale(const WheelGeometry& geometry, int sign);

enum class OdriveInputMode : int { passthrough = 1, vel_ramp = 2 };

struct OdriveConfig {
  double encoder_period_s = 0.01;   ///< the drives' encoder_msg_rate_ms
  double heartbeat_period_s = 0.1;  ///< the drives' heartbeat_msg_rate_ms
  OdriveInputMode input_mode = OdriveInputMode::passthrough;
  double enable_retry_s = 0.2;  ///< re-send Set_Axis_State while not yet closed loop
};

struct Cia402Config {
  double velocity_units_per_rev_s = 1.0;  ///< 0x60FF/0x606C units per motor rev/s
  double position_units_per_rev = 1.0;    ///< 0x6064 units per motor revolution
  double pdo_period_s = 0.01;             ///< TPDO event timer
  double heartbeat_period_s = 0.1;        ///< producer heartbeat time (0x1017)
  double sdo_timeout_s = 0.05;
  int sdo_retries = 3;
  /// The host's own node id: its heartbeat (0x700 + host_node, sent every control cycle) is
  /// what the drives' heartbeat consumers (0x1016) watch.
  int host_node = 127;
  double heartbeat_consumer_s = 0.1;  ///< 0x1016 consumer time; 0: not configured, no heartbeat
  /// 0x6007 abort connection option code: what a drive does when it loses the host (RPDO
  /// timeout, heartbeat consumer): 0 none, 1 fault, 2 disable voltage, 3 quick stop.
  int on_host_loss = 3;
};

enum class SignalType : int { unsigned_int = 0, signed_int = 1, float32 = 2 };

/// One value inside a frame, for drives described in YAML (`protocol: mapped`).
/// Little-endian signals start at bit `offset_bits` counted from bit 0 of byte 0 (Intel order);
/// big-endian ones must be byte-aligned (offset and size multiples of 8).
struct SignalSpec {
  bool present = false;
  std::uint32_t id = 0;
  bool extended = false;
  int dlc = 8;  ///< frame length we send (setpoints) or the least we accept (feedback)
  int offset_bits = 0;
  int bits = 16;
  SignalType type = SignalType::signed_int;
  bool big_endian = false;
  double scale = 1.0;          ///< physical value (mm/s, mm) = raw × scale
  double period_s = 0.0;       ///< expected period of a received signal
  double stale_after_s = 0.0;  ///< 0: stale_periods × period_s
};

struct MappedWheelConfig {
  SignalSpec setpoint;   ///< required: wheel speed command, mm/s per unit
  SignalSpec velocity;   ///< required: measured wheel speed, mm/s per unit
  SignalSpec position;   ///< optional: wheel travel, mm per unit
  SignalSpec heartbeat;  ///< optional: any frame with this id is a heartbeat
  SignalSpec fault;      ///< optional: non-zero raw value = fault (the value is the code)
};

struct MappedConfig {
  std::array<MappedWheelConfig, 2> wheels{};  ///< left, right
  double setpoint_period_s = 0.0;  ///< informational: setpoints go out every control cycle
};

struct SafetyConfig {
  double stale_periods = 3.0;    ///< feedback older than this many of its periods is stale
  int max_send_failures = 3;     ///< consecutive failed setpoint sends before stopping
  int startup_zero_cycles = 2;   ///< zero setpoints sent before the drives are enabled
  int shutdown_zero_cycles = 2;  ///< zero setpoints sent before the drives are idled
  double enable_timeout_s = 2.0;
};

struct DriveConfig {
  DriveProtocolKind protocol = DriveProtocolKind::odrive;
  WheelGeometry wheel;
  std::array<WheelDriveConfig, 2> drives{};  ///< left, right
  OdriveConfig odrive;
  Cia402Config cia402;
  MappedConfig mapped;
  SafetyConfig safety;

  WheelScale scale(Wheel w) const { return make_wheel_scale(wheel, drives[index(w)].sign); }
  /// Period of odometry / heartbeat frames for the chosen protocol (the slower wheel).
  double odometry_period_s() const;
  double heartbeat_period_s() const;
  /// Age beyond which odometry / heartbeat are stale: an explicit stale_after_s (mapped
  /// drives), else stale_periods × the period.
  double odometry_stale_s() const;
  double heartbeat_stale_s() const;
};

/// Throws nav::Error with FILE:LINE:COL on the first problem.
DriveConfig load_drive_config_file(const std::string& path);
DriveConfig load_drive_config_string(const std::string& yaml_text, const std::string& file_name);

/// Supervisor limits from a drive configuration: staleness = stale_periods × the feedback's
/// period.
drive::SupervisorLimits supervisor_limits(const DriveConfig& config);

}  // namespace nav::can
