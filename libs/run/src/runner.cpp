#include "nav/run/runner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "nav/core/cpu_time.hpp"
#include "nav/drive/drive_session.hpp"
#include "nav/run/clearance.hpp"
#include "nav/run/latency.hpp"
#include "nav/run/leg_follower.hpp"
#include "nav/run/odometry.hpp"
#include "nav/run/opponents.hpp"
#include "nav/run/shapes.hpp"
#include "nav/trajectory/log.hpp"

namespace nav::run {

const char* to_string(RunOutcome outcome) {
  switch (outcome) {
    case RunOutcome::reached:
      return "reached";
    case RunOutcome::timed_out:
      return "timed-out";
    case RunOutcome::no_path:
      return "no-path";
    case RunOutcome::collision:
      return "collision";
    case RunOutcome::drive_fault:
      return "drive-fault";
    case RunOutcome::interrupted:
      return "interrupted";
  }
  return "?";
}

namespace {

using geometry::Pose;
using geometry::Vec2;

// The scripted opponent (simulation): it truly stands where the script puts it, and the
// controller sees it grown by how far it comes at its present speed while the robot stops.
class ScriptedOpponent {
 public:
  explicit ScriptedOpponent(const OpponentScript& script) : script_(script), player_(script) {}

  void place(double t_s, Vec2 robot_at, double robot_speed_mm_s, const dwa::RobotLimits& limits,
             double latency_s, OpponentDiscs& out) {
    const OpponentPlayer::Step step = player_.step(t_s, robot_at);
    const double speed_mm_s = step.dt_s > 0.0 && std::isfinite(last_.x)
                                  ? geometry::distance(step.position, last_) / step.dt_s
                                  : 0.0;
    last_ = step.position;
    out.clear();
    out.add(step.position, script_.radius_mm,
            approach_while_stopping_mm(speed_mm_s, robot_speed_mm_s, limits.wheels.max_accel_mm_s2,
                                       limits.cycle_s, latency_s));
  }

 private:
  const OpponentScript& script_;
  OpponentPlayer player_;
  Vec2 last_{NAN, NAN};
};

// The loop's state between cycles, and its steps. Built once per run (allocates, may throw);
// cycle() never allocates (the finishing message aside) and never throws.
class MissionLoop {
 public:
  explicit MissionLoop(const RunSetup& setup)
      : setup_(setup),
        params_(setup.params),
        legs_(setup.mission.legs),
        geometry_(*setup.bundle, setup.mission, setup.start, setup.params),
        limits_(limits_of(setup.bundle->map.robot)),
        controller_(geometry_.leg_shape(0).world, limits_, params_.controller),
        session_(*setup.drives, supervisor_limits_of(setup)),
        odometry_(limits_.wheel_base_mm, setup.start),
        follower_(controller_, params_, setup.start.position()),
        in_flight_(params_.latency_compensation_s, limits_.cycle_s) {
    if (setup.opponent != nullptr) scripted_.emplace(*setup.opponent);
    if (setup.log != nullptr) log_.emplace(*setup.log);
    follower_.start(legs_.front(), geometry_.leg_shape(0), geometry_.leg_grid(0), 0.0);
    last_position_ =
        setup.truth != nullptr ? setup.truth->true_pose().position() : setup.start.position();
  }

  /// One control cycle at t_s; false once the run is over.
  bool cycle(drive::MonoTime now, double t_s);
  RunReport& report() { return report_; }

 private:
  static dwa::RobotLimits limits_of(const map::Robot& r) {
    return {r.wheel_base_mm, {r.max_wheel_speed_mm_s, r.max_wheel_accel_mm_s2}, r.cycle_s};
  }
  // Odometry faster than the robot's wheels can go is a fault (a rebooted drive counting from
  // zero, a corrupted frame), unless the caller set its own limit.
  static drive::SupervisorLimits supervisor_limits_of(const RunSetup& setup) {
    drive::SupervisorLimits l = setup.supervisor;
    if (l.max_wheel_speed_mm_s <= 0.0)
      l.max_wheel_speed_mm_s = setup.bundle->map.robot.max_wheel_speed_mm_s;
    return l;
  }
  void finish(RunOutcome outcome, const char* message) {
    if (finished_) return;
    finished_ = true;
    report_.outcome = outcome;
    report_.message = message;  // allocates once, at the end of the run
    session_.request_shutdown();
  }
  /// The leg follower's cycle and what its event means for the mission.
  dwa::WheelSpeeds follow(double t_s, const Pose& est, dwa::WheelSpeeds measured,
                          const char*& status);
  /// Travelled path, true clearance, the log row.
  void book(double t_s, const Pose& est, const Pose& odometry_pose, dwa::WheelSpeeds measured,
            dwa::WheelSpeeds sent, const char* status, double compute_ms);

  const RunSetup& setup_;
  const RunParams& params_;
  const std::vector<Leg>& legs_;
  MissionGeometry geometry_;
  const dwa::RobotLimits limits_;
  dwa::Controller controller_;
  drive::DriveSession session_;
  Odometry odometry_;
  LegFollower follower_;
  CommandsInFlight in_flight_;
  OpponentDiscs opponents_;
  std::optional<ScriptedOpponent> scripted_;
  std::optional<trajectory::Writer> log_;
  RunReport report_;
  std::size_t leg_index_ = 0;
  Vec2 last_position_;
  bool finished_ = false;
  int stopped_cycles_ = 0;
};

bool MissionLoop::cycle(drive::MonoTime now, double t) {
  const double compute_start_ms = thread_cpu_ms();
  setup_.drives->poll(drive::Duration{0});
  const drive::SupervisorDecision decision = session_.decide(now);
  const drive::DrivesFeedback& fb = session_.feedback();
  if (decision.integrate_pose) {
    odometry_.update(fb.wheels[0].position_mm, fb.wheels[1].position_mm);
  } else {
    odometry_.hold(fb.wheels[0].position_mm, fb.wheels[1].position_mm);
  }
  // The command sent now acts latency_s later: plan from where the robot will be then.
  Pose est = odometry_.pose();
  dwa::WheelSpeeds measured{fb.wheels[0].velocity_mm_s, fb.wheels[1].velocity_mm_s};
  const Pose odometry_pose = est;
  if (in_flight_.count() > 0) in_flight_.predict(est, measured, limits_);
  if (scripted_) {
    const Vec2 robot_at =
        setup_.truth != nullptr ? setup_.truth->true_pose().position() : est.position();
    const double robot_speed_mm_s =
        std::max(std::abs(fb.wheels[0].velocity_mm_s), std::abs(fb.wheels[1].velocity_mm_s));
    scripted_->place(t, robot_at, robot_speed_mm_s, limits_, params_.latency_compensation_s,
                     opponents_);
  }

  dwa::WheelSpeeds command{0.0, 0.0};
  const char* status = drive::to_string(decision.mode);
  if (setup_.interrupt != nullptr && *setup_.interrupt != 0) {
    finish(RunOutcome::interrupted, "interrupted: stopping the drives");
  }
  if (decision.mode == drive::SupervisorMode::stopped && !finished_) {
    char text[120];
    std::snprintf(text, sizeof text, "drives stopped: %s", drive::to_string(decision.reason));
    finish(RunOutcome::drive_fault, text);
  }
  if (decision.mode == drive::SupervisorMode::running && !finished_ && leg_index_ < legs_.size()) {
    command = follow(t, est, measured, status);
  }
  // Send what the supervisor allows; what went out joins the commands in flight.
  const drive::CycleReport sent = session_.apply(command.left_mm_s, command.right_mm_s);
  const dwa::WheelSpeeds out{sent.sent_left_mm_s, sent.sent_right_mm_s};
  in_flight_.push(out);
  const double compute_ms = thread_cpu_ms() - compute_start_ms;
  report_.worst_cycle_ms = std::max(report_.worst_cycle_ms, compute_ms);
  ++report_.cycles;
  book(t, est, odometry_pose, measured, out, status, compute_ms);

  if (decision.mode == drive::SupervisorMode::done) return false;
  // Zero went out this cycle; one more, then report.
  if (decision.mode == drive::SupervisorMode::stopped && ++stopped_cycles_ >= 2) return false;
  report_.time_s = t;
  return true;
}

dwa::WheelSpeeds MissionLoop::follow(double t, const Pose& est, dwa::WheelSpeeds measured,
                                     const char*& status) {
  const LegStep step =
      follower_.step({t, est, measured, opponents_.for_controller(), opponents_.for_planner()});
  if (step.status != nullptr) status = step.status;
  report_.shortest_mm += step.first_path_mm;
  switch (step.event) {
    case LegEvent::driving:
      break;
    case LegEvent::reached:
      ++report_.legs_reached;
      if (++leg_index_ == legs_.size()) {
        finish(RunOutcome::reached, "reached");
      } else {
        follower_.start(legs_[leg_index_], geometry_.leg_shape(leg_index_),
                        geometry_.leg_grid(leg_index_), t);
      }
      break;
    case LegEvent::timed_out:
      finish(RunOutcome::timed_out, step.message);
      break;
    case LegEvent::no_path:
      finish(RunOutcome::no_path, step.message);
      break;
  }
  return step.command;
}

void MissionLoop::book(double t, const Pose& est, const Pose& odometry_pose,
                       dwa::WheelSpeeds measured, dwa::WheelSpeeds sent, const char* status,
                       double compute_ms) {
  const sim::GroundTruth* truth = setup_.truth;
  const Pose shown = truth != nullptr ? truth->true_pose() : est;
  report_.path_length_mm += geometry::distance(shown.position(), last_position_);
  last_position_ = shown.position();
  const std::size_t shown_leg = std::min(leg_index_, legs_.size() - 1);
  if (truth != nullptr) {
    const double c = true_clearance_mm(geometry_.leg_shape(shown_leg).exact, shown, opponents_);
    report_.min_clearance_mm =
        std::isnan(report_.min_clearance_mm) ? c : std::min(report_.min_clearance_mm, c);
    if (c <= 0.0) finish(RunOutcome::collision, "collision: the robot touched an obstacle");
  }
  if (!log_) return;
  trajectory::RowView row;
  row.t_s = t;
  row.pose = shown;
  row.v_left_mm_s = truth != nullptr ? truth->wheel_speed_mm_s(0) : measured.left_mm_s;
  row.v_right_mm_s = truth != nullptr ? truth->wheel_speed_mm_s(1) : measured.right_mm_s;
  row.cmd_left_mm_s = sent.left_mm_s;
  row.cmd_right_mm_s = sent.right_mm_s;
  row.shape = legs_[shown_leg].shape.c_str();
  row.est = odometry_pose;
  row.status = status;
  row.leg = leg_index_;
  if (!opponents_.empty()) row.opponent = opponents_.center(0);
  row.cycle_ms = compute_ms;
  log_->write(row);
}

}  // namespace

RunReport run_mission(const RunSetup& setup) {
  MissionLoop loop(setup);
  const drive::MonoTime t0 = setup.clock->now();
  for (;;) {
    const drive::MonoTime now = setup.clock->now();
    if (!loop.cycle(now, drive::seconds(now - t0))) break;
    setup.clock->next_cycle(setup.bundle->map.robot.cycle_s);
  }
  RunReport& report = loop.report();
  if (report.outcome == RunOutcome::reached) {
    char text[200];
    std::snprintf(text, sizeof text, "reached %d of %zu goals", report.legs_reached,
                  setup.mission.legs.size());
    report.message = text;
  }
  return report;
}

}  // namespace nav::run
