#pragma once
// Missions (a sequence of goals with a robot shape and options per leg) and scripted opponents.

#include <optional>
#include <string>
#include <vector>

#include "nav/dwa/controller.hpp"
#include "nav/geometry/vec2.hpp"
#include "nav/map/map.hpp"

namespace nav::run {

struct Leg {
  std::string goal_name;  ///< the map's goal name, or "" for a pose given by coordinates
  geometry::Pose goal;
  /// Turn to goal.theta_rad at the end. check_mission_feasibility sets it (and the heading) for
  /// a goal given without one where the outline fits only at some headings.
  bool final_heading = true;
  std::string shape = "default";
  bool no_reverse = false;
  std::optional<dwa::Ranking> ranking;  ///< overrides the run's ranking for this leg
  /// > 0: this leg's own goal tolerance (mm) and time limit (s) instead of the run's.
  double tolerance_mm = 0.0;
  double time_limit_s = 0.0;
};

struct Mission {
  std::vector<Leg> legs;
};

/// A goal argument: a goal name of the map, or "X,Y" / "X,Y,DEG" in mm and degrees.
/// Throws nav::Error for an unknown name or malformed numbers.
Leg parse_goal_argument(const std::string& text, const map::Map& map);

/// mission: [{goal: NAME | [x_mm, y_mm, theta_deg] | [x_mm, y_mm], shape: S, no_reverse: B,
///            ranking: dwa | gdwa-rhc}, ...]
Mission load_mission_file(const std::string& path, const map::Map& map);

/// An opponent driving through waypoints (a disc): at constant speed, or, with accel_mm_s2,
/// like a robot that starts, brakes to a stop at each waypoint and turns there.
struct OpponentScript {
  std::vector<geometry::Vec2> waypoints;
  double speed_mm_s = 300.0;
  /// > 0: it accelerates and brakes at this rate (mm/s²), stopping at every waypoint; 0: it
  /// keeps speed_mm_s through the waypoints and turns round there at once (an unbounded
  /// acceleration no robot has: the harshest case for a tracker).
  double accel_mm_s2 = 0.0;
  double radius_mm = 150.0;
  double start_s = 0.0;  ///< it waits at the first waypoint until then
  bool loop = false;
  /// > 0: the opponent gives way like a robot with its own avoidance: it stands still while
  /// its next step would bring its centre closer to the robot's fulcrum and nearer than this
  /// (mm; the true pose in simulation), and after 2 s of that turns back along its route.
  /// 0: it follows its script whatever the robot does.
  double give_way_mm = 0.0;
  geometry::Vec2 position_at(double t_s) const;
};

/// Plays an OpponentScript cycle by cycle against the robot: the script's clock follows the
/// caller's, except while the opponent gives way (give_way_mm); after 2 s of giving way it runs
/// the script backwards, turning back along its route (the two would wait for each other), and
/// forwards again once back at its start. No allocation.
class OpponentPlayer {
 public:
  explicit OpponentPlayer(const OpponentScript& script) : script_(&script) {}
  struct Step {
    geometry::Vec2 position;  ///< the opponent's centre now
    double dt_s = 0.0;        ///< time since the previous step (0 at the first)
  };
  /// The opponent at t_s (not before the previous step's), the robot's fulcrum at robot.
  Step step(double t_s, geometry::Vec2 robot);

 private:
  const OpponentScript* script_;
  double script_t_s_ = 0.0, last_t_s_ = 0.0, direction_ = 1.0, waiting_s_ = 0.0;
};

/// opponent: {radius_mm: R, speed_mm_s: V, accel_mm_s2: A, start_s: T, loop: B,
///            give_way_mm: D, waypoints: [[x, y], ...]}
OpponentScript load_opponent_file(const std::string& path);

}  // namespace nav::run
