#include "nav/run/runner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "nav/core/cpu_time.hpp"
#include "nav/core/error.hpp"
#include "nav/drive/drive_session.hpp"
#include "nav/run/clearance.hpp"
#include "nav/run/latency.hpp"
#include "nav/run/leg_follower.hpp"
#include "nav/run/odometry.hpp"
#include "nav/run/opponents.hpp"
#include "nav/run/shapes.hpp"
#include "nav/sensing/convert.hpp"
#include "nav/trajectory/log.hpp"

namespace nav::run {

// A moving tracked robot's disc, for the controller, grows by its speed times this: the
// constant-velocity prediction does not see a robot turn round at the end of its way until a
// few reports later (soak, seeds 1-3: 19 runs with contact without it, 11 at 0.2 s, 13 at
// 0.3 s, which also timed out more; docs/sensing.md).
constexpr double kTurnReserve_s = 0.2;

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

// The planner sees a tracked robot as the capsule it sweeps over this long: a way round it
// that it is about to drive into is no way.
constexpr double kPlannerSweep_s = 1.0;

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
        filter_(filter_params_of(setup), setup.start, 0.0),
        tracker_(setup.params.tracker),
        follower_(controller_, params_, setup.start.position()),
        in_flight_(params_.latency_compensation_s, limits_.cycle_s) {
    if (setup.opponents.size() > OpponentDiscs::kCapacity) {
      throw Error("at most " + std::to_string(OpponentDiscs::kCapacity) +
                  " scripted opponents, not " + std::to_string(setup.opponents.size()));
    }
    scripted_.reserve(setup.opponents.size());
    for (std::size_t i = 0; i < setup.opponents.size(); ++i) {
      scripted_.emplace_back(setup.opponents[i], static_cast<int>(i) + 1);
    }
    tracking_ = setup.sensors != nullptr && setup.opponents_from_sensors;
    if (setup.log != nullptr) log_.emplace(*setup.log);
    follower_.start(legs_.front(), geometry_.leg_shape(0), geometry_.leg_grid(0), 0.0,
                    &geometry_.leg_dock(0));
    last_position_ =
        setup.truth != nullptr ? setup.truth->true_pose().position() : setup.start.position();
  }

  /// One control cycle at t_s; false once the run is over.
  bool cycle(drive::MonoTime now, double t_s);
  /// The run's report, with the filter's and the tracker's counts as they stand.
  RunReport& report() {
    report_.localisation = filter_.counters();
    report_.tracks_started = tracker_.counters().started;
    return report_;
  }

 private:
  static dwa::RobotLimits limits_of(const map::Robot& r) {
    return {r.wheel_base_mm, {r.max_wheel_speed_mm_s, r.max_wheel_accel_mm_s2}, r.cycle_s};
  }
  static estimate::PoseFilterParams filter_params_of(const RunSetup& setup) {
    estimate::PoseFilterParams p = setup.params.pose_filter;
    p.wheel_base_mm = setup.bundle->map.robot.wheel_base_mm;
    return p;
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
  /// The scripted opponents' true places, and the sensors' messages into the filter and the
  /// tracker.
  void sense(double t_s, double mono_s, const Pose& believed);
  /// The other robots as the controller and the planner see them this cycle.
  void place_opponents(double t_s, double robot_speed_mm_s);
  /// The leg follower's cycle and what its event means for the mission.
  dwa::WheelSpeeds follow(double t_s, const Pose& est, dwa::WheelSpeeds measured,
                          const char*& status);
  /// Travelled path, true clearance, the log row.
  void book(double t_s, const estimate::PoseEstimate& estimate, dwa::WheelSpeeds measured,
            dwa::WheelSpeeds sent, const char* status, double compute_ms);

  const RunSetup& setup_;
  const RunParams& params_;
  const std::vector<Leg>& legs_;
  MissionGeometry geometry_;
  const dwa::RobotLimits limits_;
  dwa::Controller controller_;
  drive::DriveSession session_;
  estimate::PoseFilter filter_;
  estimate::Tracker tracker_;
  WheelTravel travel_;
  LegFollower follower_;
  CommandsInFlight in_flight_;
  std::vector<ScriptedOpponent> scripted_;
  bool tracking_ = false;
  std::array<sensing::SimRobot, OpponentDiscs::kCapacity> true_robots_{};
  OpponentDiscs truth_;  ///< the scripted opponents' true outlines (clearance, log)
  OpponentDiscs seen_;   ///< the other robots as the controller and the planner see them
  std::array<collision::MovingDisc, OpponentDiscs::kCapacity> discs_{};
  std::size_t disc_count_ = 0;
  std::array<sensing::Message, 16> inbox_{};
  std::array<estimate::Detection, sensing::kMaxRobots> detections_{};
  double margin_mm_ = 0.0;
  double sigma_mm_ = 0.0;  ///< the estimate's 1-σ position radius while localised (else 0)
  std::optional<trajectory::Writer> log_;
  RunReport report_;
  std::size_t leg_index_ = 0;
  Vec2 last_position_;
  bool finished_ = false;
  int stopped_cycles_ = 0;
};

void MissionLoop::sense(double t, double mono_s, const Pose& believed) {
  const Vec2 robot_at =
      setup_.truth != nullptr ? setup_.truth->true_pose().position() : believed.position();
  truth_.clear();
  for (std::size_t i = 0; i < scripted_.size(); ++i) {
    true_robots_[i] = scripted_[i].step(t, robot_at);
    truth_.add({true_robots_[i].x_mm, true_robots_[i].y_mm}, true_robots_[i].radius_mm, 0.0);
  }
  if (setup_.sensors == nullptr) return;
  setup_.sensors->set_true_robots(std::span(true_robots_.data(), scripted_.size()));
  const std::size_t n = setup_.sensors->take(t, mono_s, inbox_);
  for (std::size_t i = 0; i < n; ++i) {
    const sensing::Message& m = inbox_[i];
    if (m.kind == sensing::MessageKind::pose) {
      filter_.correct(sensing::to_measurement(m.pose));
    } else if (m.kind == sensing::MessageKind::robots && tracking_) {
      const std::size_t k = sensing::to_detections(m.robots, detections_);
      tracker_.update(m.robots.t_s, std::span(detections_.data(), k));
    }
  }
}

void MissionLoop::place_opponents(double t, double robot_speed_mm_s) {
  seen_.clear();
  disc_count_ = 0;
  if (!tracking_) {
    // Scripted opponents seen as they are, standing still during the check, grown by how far
    // they come while the robot stops.
    for (std::size_t i = 0; i < scripted_.size(); ++i) {
      const sensing::SimRobot& r = true_robots_[i];
      const double speed_mm_s = std::hypot(r.vx_mm_s, r.vy_mm_s);
      seen_.add(
          {r.x_mm, r.y_mm}, r.radius_mm,
          approach_while_stopping_mm(speed_mm_s, robot_speed_mm_s, limits_.wheels.max_accel_mm_s2,
                                     limits_.cycle_s, params_.latency_compensation_s));
    }
    return;
  }
  // Tracks, predicted to when the command sent now acts; the controller follows each over its
  // motions at its estimated velocity, grown by its uncertainty and by our margin (the disc
  // check holds the real outline).
  const std::span<const estimate::TrackOutput> tracks =
      tracker_.predict(t + params_.latency_compensation_s);
  for (const estimate::TrackOutput& k : tracks) {
    if (!seen_.add_moving({k.x_mm, k.y_mm}, k.grown_radius_mm, {k.vx_mm_s, k.vy_mm_s},
                          kPlannerSweep_s)) {
      break;
    }
    // A moving robot may turn towards us before the tracker sees it (kTurnReserve_s).
    const double reserve_mm = kTurnReserve_s * std::hypot(k.vx_mm_s, k.vy_mm_s);
    discs_[disc_count_++] = collision::MovingDisc{
        {k.x_mm, k.y_mm}, k.grown_radius_mm + margin_mm_ + reserve_mm, {k.vx_mm_s, k.vy_mm_s}};
  }
}

bool MissionLoop::cycle(drive::MonoTime now, double t) {
  const double compute_start_ms = thread_cpu_ms();
  setup_.drives->poll(drive::Duration{0});
  const drive::SupervisorDecision decision = session_.decide(now);
  const drive::DrivesFeedback& fb = session_.feedback();
  if (decision.integrate_pose) {
    const WheelTravel_mm d = travel_.update(fb.wheels[0].position_mm, fb.wheels[1].position_mm);
    filter_.predict({t, d.left, d.right});
  } else {
    travel_.hold(fb.wheels[0].position_mm, fb.wheels[1].position_mm);
  }
  sense(t, drive::seconds(now.time_since_epoch()), filter_.pose());
  const estimate::PoseEstimate estimate = filter_.estimate();
  report_.max_sigma_mm = std::max(report_.max_sigma_mm, estimate.sigma_position_mm);
  // The margin follows the uncertainty, within its bound.
  margin_mm_ = setup_.margin_follows_sigma
                   ? std::clamp(params_.margin_sigma_k * estimate.sigma_position_mm,
                                params_.safety_margin_mm, params_.max_safety_margin_mm)
                   : params_.safety_margin_mm;
  sigma_mm_ = setup_.margin_follows_sigma ? estimate.sigma_position_mm : 0.0;
  // The command sent now acts latency_s later: plan from where the robot will be then.
  Pose est = estimate.pose;
  dwa::WheelSpeeds measured{fb.wheels[0].velocity_mm_s, fb.wheels[1].velocity_mm_s};
  if (in_flight_.count() > 0) in_flight_.predict(est, measured, limits_);
  place_opponents(
      t, std::max(std::abs(fb.wheels[0].velocity_mm_s), std::abs(fb.wheels[1].velocity_mm_s)));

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
  book(t, estimate, measured, out, status, compute_ms);

  if (decision.mode == drive::SupervisorMode::done) return false;
  // Zero went out this cycle; one more, then report.
  if (decision.mode == drive::SupervisorMode::stopped && ++stopped_cycles_ >= 2) return false;
  report_.time_s = t;
  return true;
}

dwa::WheelSpeeds MissionLoop::follow(double t, const Pose& est, dwa::WheelSpeeds measured,
                                     const char*& status) {
  LegInput in{t, est, measured, {}, seen_.for_planner()};
  if (tracking_) {
    in.discs = std::span<const collision::MovingDisc>(discs_.data(), disc_count_);
  } else {
    in.moving = seen_.for_controller();
  }
  in.margin_mm = margin_mm_;
  in.sigma_mm = sigma_mm_;
  const LegStep step = follower_.step(in);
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
                        geometry_.leg_grid(leg_index_), t, &geometry_.leg_dock(leg_index_));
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

void MissionLoop::book(double t, const estimate::PoseEstimate& estimate, dwa::WheelSpeeds measured,
                       dwa::WheelSpeeds sent, const char* status, double compute_ms) {
  const sim::GroundTruth* truth = setup_.truth;
  const Pose shown = truth != nullptr ? truth->true_pose() : estimate.pose;
  report_.path_length_mm += geometry::distance(shown.position(), last_position_);
  last_position_ = shown.position();
  const std::size_t shown_leg = std::min(leg_index_, legs_.size() - 1);
  const ShapeRuntime& shape = geometry_.leg_shape(shown_leg);
  if (truth != nullptr) {
    const double c = true_clearance_mm(shape.exact, shown, truth_);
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
  row.est = estimate.pose;
  row.est_sigma_mm = estimate.sigma_position_mm;
  row.est_sigma_theta_rad = estimate.sigma_theta_rad;
  row.margin_mm = shape.margin_at(margin_mm_);
  row.localisation = estimate::to_string(estimate.status);
  row.tracks = static_cast<int>(tracking_ ? tracker_.size() : 0);
  row.status = status;
  row.leg = leg_index_;
  // The opponents' true centres in simulation; on the robot, the first tracks.
  const OpponentDiscs& opponents = truth_.empty() ? seen_ : truth_;
  if (opponents.size() > 0) row.opponent = opponents.center(0);
  if (opponents.size() > 1) row.opponent2 = opponents.center(1);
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
