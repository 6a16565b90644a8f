#pragma once
// Sensor messages in CAN frames on nav-run's bus, as the sensors file describes them
// (nav/sensing/sensors_config.hpp, docs/sensing.md): a pose frame and up to four robot frames,
// each with its own id and signals (bit offset and size, type, byte order, scale), decoded
// with the mapped drives' signal codec (nav::can::mapped). No allocation, no exceptions.
//
// Time: a frame's reception time (CanFrame::time, monotonic) minus its age signal, or minus
// the configured constant latency_s when it has none.

#include <cstdint>

#include "nav/can/frame.hpp"
#include "nav/sensing/messages.hpp"
#include "nav/sensing/sensors_config.hpp"

namespace nav::sensing {

enum class CanDecodeStatus : std::uint8_t {
  not_ours = 0,      ///< another frame (drives, other nodes): ignore
  message = 1,       ///< `out` holds a pose or a one-robot robots message
  not_detected = 2,  ///< a robot frame whose `valid` signal is 0: nothing seen
  malformed = 3,     ///< one of ours, but unusable (see CanDecodeError)
};

enum class CanDecodeError : std::uint8_t {
  none = 0,
  remote_request = 1,  ///< an RTR frame with one of our ids
  too_short = 2,       ///< dlc below the configured length
  non_finite = 3,      ///< a float32 signal is NaN or infinite
  bad_sigma = 4,       ///< σ <= 0
  bad_radius = 5,      ///< radius <= 0
  bad_age = 6,         ///< age < 0
  bad_id = 7,          ///< robot id signal negative or too large
};
const char* to_string(CanDecodeError error);

struct CanDecodeStats {
  std::uint64_t messages = 0;
  std::uint64_t not_detected = 0;
  std::uint64_t malformed = 0;
  CanDecodeError first_error = CanDecodeError::none;
  CanDecodeError last_error = CanDecodeError::none;
};

class CanSensorCodec {
 public:
  explicit CanSensorCodec(const SensorsConfig& config) noexcept;

  /// True when the frame has one of the sensor ids (so the drives need not look at it).
  bool is_sensor_frame(const can::CanFrame& frame) const noexcept;

  /// Decodes a received frame; updates the statistics.
  CanDecodeStatus decode(const can::CanFrame& frame, Message& out) noexcept;

  /// The sending side (nav-sim, tests): the frame for `pose` (its age now_s − t_s goes into the
  /// age signal when there is one). False without a pose frame in the configuration.
  bool encode_pose(const PoseMessage& pose, double now_s, can::CanFrame& out) const noexcept;
  /// The frame of robot slot `slot` (0..can_robot_count-1) for `robot` seen at t_s.
  bool encode_robot(std::size_t slot, const RobotReport& robot, double t_s, double now_s,
                    can::CanFrame& out) const noexcept;

  const CanDecodeStats& stats() const noexcept { return stats_; }

 private:
  CanDecodeStatus fail(CanDecodeError e) noexcept;

  CanPoseSource pose_;
  std::array<CanRobotSource, kMaxRobots> robots_{};
  std::size_t robot_count_ = 0;
  CanDecodeStats stats_;
};

}  // namespace nav::sensing
