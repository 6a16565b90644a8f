#pragma once
// What the live sensors report, whatever carries it (UDP JSON datagrams, CAN frames, the
// simulated sensors): fixed-size structs, no allocation. Units mm, mm/s, rad, s; times in
// seconds on nav-run's monotonic clock (docs/sensing.md says how each source gets there).

#include <array>
#include <cstddef>
#include <cstdint>

namespace nav::sensing {

/// Other robots in one report at most (opponents and our partner).
inline constexpr std::size_t kMaxRobots = 4;

/// An absolute localisation of our robot (world frame).
struct PoseMessage {
  double t_s = 0.0;  ///< when the pose was true
  double x_mm = 0.0;
  double y_mm = 0.0;
  bool has_theta = false;
  double theta_rad = 0.0;
  double sigma_xy_mm = 0.0;      ///< σ of x and of y
  double sigma_theta_rad = 0.0;  ///< σ of θ (when has_theta)
};

struct RobotReport {
  int id = -1;  ///< the detector's id of the robot, -1 when it gives none
  double x_mm = 0.0;
  double y_mm = 0.0;
  double radius_mm = 0.0;
  bool has_velocity = false;
  double vx_mm_s = 0.0;
  double vy_mm_s = 0.0;
};

/// The other robots the detector saw at t_s (possibly none).
struct RobotsMessage {
  double t_s = 0.0;
  std::size_t count = 0;
  std::array<RobotReport, kMaxRobots> robots{};
};

enum class MessageKind : std::uint8_t { none = 0, pose = 1, robots = 2 };

struct Message {
  MessageKind kind = MessageKind::none;
  PoseMessage pose;      ///< kind pose
  RobotsMessage robots;  ///< kind robots
};

}  // namespace nav::sensing
