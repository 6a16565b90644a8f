#pragma once
// The seam between the controller and the motors: wheel setpoints in mm/s go out, wheel
// odometry, heartbeats and faults come back with monotonic timestamps. Implemented by the drive
// protocols over a CAN bus (nav::can::BusWheelDrives: ODrive CAN Simple, CiA 402, mapped) and by
// the simulated robot in-process (nav::sim::ModelDrives). Nothing here names a transport: the
// link's health is a plain record the implementation fills. Per-cycle calls never throw and
// never allocate.

#include <array>
#include <cstddef>
#include <cstdint>

#include "nav/drive/time.hpp"

namespace nav::drive {

/// Result of a non-blocking send.
enum class SendStatus : int {
  ok = 0,           ///< handed to the kernel / adapter / socket (or the model)
  would_block = 1,  ///< transmit queue full (EAGAIN, ENOBUFS): transient, retry next cycle
  bus_off = 2,      ///< the link is down (CAN controller bus-off, interface down)
  io_error = 3,     ///< the device or socket failed (unplugged adapter, closed peer)
  invalid = 4,      ///< the message is malformed (id too wide, dlc > 8)
};
const char* to_string(SendStatus status);

/// Worse of two send results (ok < would_block < bus_off < io_error < invalid).
inline SendStatus worse(SendStatus a, SendStatus b) {
  return static_cast<int>(a) >= static_cast<int>(b) ? a : b;
}

enum class Wheel : int { left = 0, right = 1 };
constexpr std::size_t index(Wheel w) { return static_cast<std::size_t>(w); }

/// Drive state as the protocol reports it.
enum class AxisStatus : int {
  unknown = 0,   ///< nothing heard yet
  idle = 1,      ///< powered down / disarmed (ODrive IDLE, CiA 402 not operation enabled)
  enabling = 2,  ///< on the way to closed-loop control
  enabled = 3,   ///< closed-loop velocity control: setpoints are obeyed
  fault = 4,     ///< the drive reports an error
};
const char* to_string(AxisStatus status);

struct WheelFeedback {
  double position_mm = 0.0;    ///< wheel travel, + forward (after sign and gearing)
  double velocity_mm_s = 0.0;  ///< wheel surface speed, + forward
  bool has_odometry = false;
  MonoTime odometry_time{};  ///< reception time of the last odometry frame
  bool has_heartbeat = false;
  MonoTime heartbeat_time{};
  AxisStatus status = AxisStatus::unknown;
  bool fault = false;
  std::uint32_t fault_code = 0;  ///< protocol-specific (ODrive axis_error, CiA 402 EMCY code)
};

/// The link's health: what the transport reported besides the frames, counted (nav::can fills
/// it, fold_bus_events in nav/can/bus_health.hpp, and describe_bus_health prints it; all zero
/// in-process). The supervisor reads bus_off and device_lost.
struct BusHealth {
  bool bus_off = false;      ///< set by a bus-off event or send, cleared by a restart event
  bool device_lost = false;  ///< adapter unplugged / socket failed: permanent
  std::uint64_t frames_received = 0;
  std::uint32_t error_frames = 0;
  std::uint32_t malformed_inputs = 0;
  std::uint32_t first_malformed_detail = 0;  ///< malformed_reason() of the first one
  std::uint32_t rx_overflows = 0;
  std::uint32_t error_passive_events = 0;
  std::uint32_t bus_off_events = 0;
  std::uint32_t sequence_gaps = 0;      ///< cannelloni: times the sequence skipped
  std::uint64_t datagrams_missing = 0;  ///< cannelloni: sequence numbers skipped in all
  std::uint32_t adapter_errors = 0;     ///< SLCAN BELL replies
  MonoTime last_event_time{};
};

struct DrivesFeedback {
  std::array<WheelFeedback, 2> wheels{};
  BusHealth bus{};
  const WheelFeedback& operator[](Wheel w) const { return wheels[index(w)]; }
};

/// Progress of WheelDrives::enable.
enum class EnableStatus : int {
  in_progress = 0,  ///< keep calling enable() each cycle
  enabled = 1,      ///< both axes report closed-loop control
  failed = 2,       ///< a drive refused (fault, SDO abort, retries exhausted)
};
const char* to_string(EnableStatus status);

class WheelDrives {
 public:
  virtual ~WheelDrives() = default;

  /// Velocity setpoints at the wheels, + forward. Returns the worse of the two sends.
  virtual SendStatus send_velocity(double left_mm_s, double right_mm_s) noexcept = 0;

  /// Advances the enable sequence (configuration, then closed loop). Call once per cycle,
  /// after sending zero setpoints, until it returns enabled or failed.
  virtual EnableStatus enable(MonoTime now) noexcept = 0;

  /// Disarms both axes (ODrive IDLE, CiA 402 shutdown with zero velocity).
  virtual SendStatus idle() noexcept = 0;

  /// Asks the drives to clear latched errors (an operator action; never automatic).
  virtual SendStatus clear_errors() noexcept = 0;

  /// Waits up to `timeout` for input and folds everything received into feedback().
  virtual void poll(Duration timeout) noexcept = 0;

  virtual const DrivesFeedback& feedback() const noexcept = 0;
};

}  // namespace nav::drive
