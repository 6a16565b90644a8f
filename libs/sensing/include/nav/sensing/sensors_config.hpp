#pragma once
// The live sensors, `tablenav-sensors/1` YAML (nav-run --sensors FILE; docs/sensing.md):
// where `pose` and `robots` messages come from (a local UDP endpoint with JSON datagrams, CAN
// frames on nav-run's bus with a described byte layout) and how much to trust them (the pose
// filter's and the tracker's parameters). Loading validates everything and reports
// `FILE:LINE:COL: error: …` like the other loaders.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "nav/can/drive_config.hpp"
#include "nav/estimate/pose_filter.hpp"
#include "nav/estimate/tracker.hpp"
#include "nav/sensing/messages.hpp"

namespace nav::sensing {

struct UdpSourceConfig {
  bool enabled = false;
  std::string host = "127.0.0.1";
  int port = 0;
  int max_datagrams_per_cycle = 16;  ///< drain() reads at most this many per cycle
};

/// One CAN frame carrying a pose. Every signal is a can::SignalSpec of this frame (id,
/// extended, dlc filled in), decoded with nav::can::mapped::decode (physical = raw × scale).
struct CanPoseSource {
  bool present = false;
  std::uint32_t id = 0;
  bool extended = false;
  int dlc = 8;                  ///< the least length accepted
  can::SignalSpec x, y;         ///< mm, required
  can::SignalSpec theta;        ///< rad, optional
  can::SignalSpec sigma_xy;     ///< mm, or the constant below
  can::SignalSpec sigma_theta;  ///< rad, or the constant below
  can::SignalSpec age;          ///< s since the measurement, or the constant latency
  double sigma_xy_mm = 0.0;
  double sigma_theta_rad = 0.0;
  double latency_s = 0.0;
};

/// One CAN frame carrying one robot (a detector sends one frame per robot it sees).
struct CanRobotSource {
  std::uint32_t id = 0;
  bool extended = false;
  int dlc = 8;
  can::SignalSpec x, y;      ///< mm, required
  can::SignalSpec radius;    ///< mm, or the constant radius_mm
  can::SignalSpec vx, vy;    ///< mm/s, optional (both or neither)
  can::SignalSpec robot_id;  ///< the detector's id, or the constant robot_id (-1: none)
  can::SignalSpec valid;     ///< optional: raw 0 means "not seen" (the frame is ignored)
  can::SignalSpec age;       ///< s, or the constant latency
  double radius_mm = 0.0;
  int robot_id_constant = -1;
  double latency_s = 0.0;
};

struct SensorsConfig {
  UdpSourceConfig udp;
  CanPoseSource can_pose;
  std::array<CanRobotSource, kMaxRobots> can_robots{};
  std::size_t can_robot_count = 0;
  /// The filter's noise, gate and delay parameters (wheel_base_mm is left 0: the robot's).
  estimate::PoseFilterParams pose_filter;
  estimate::TrackerParams tracker;
};

/// Throws nav::Error with FILE:LINE:COL on the first problem.
SensorsConfig load_sensors_config_file(const std::string& path);
SensorsConfig load_sensors_config_string(const std::string& yaml_text,
                                         const std::string& file_name);

}  // namespace nav::sensing
