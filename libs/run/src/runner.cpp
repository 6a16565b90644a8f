#include "nav/run/runner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "nav/collision/free_distance.hpp"
#include "nav/core/cpu_time.hpp"
#include "nav/core/error.hpp"
#include "nav/drive/drive_session.hpp"
#include "nav/run/clearance.hpp"
#include "nav/run/latency.hpp"
#include "nav/run/leg_follower.hpp"
#include "nav/run/match_signals.hpp"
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
// A tracked robot at least this fast also goes to the drive's check turned round
// (LegInput::turned) for collision::kTurnedRoundFor_s; slower, it is as good as standing.
constexpr double kTurnedSpeed_mm_s = 100.0;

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

const char* to_string(FailReason reason) {
  switch (reason) {
    case FailReason::no_path:
      return "no_path";
    case FailReason::timed_out:
      return "timed_out";
    case FailReason::blocked:
      return "blocked";
    case FailReason::drive_fault:
      return "drive_fault";
    case FailReason::cancelled:
      return "cancelled";
    case FailReason::superseded:
      return "superseded";
    case FailReason::estop:
      return "estop";
    case FailReason::match_over:
      return "match_over";
    case FailReason::strategy_lost:
      return "strategy_lost";
    case FailReason::collision:
      return "collision";
  }
  return "?";
}

const char* to_string(MatchState state) {
  switch (state) {
    case MatchState::none:
      return "none";
    case MatchState::waiting:
      return "waiting";
    case MatchState::running:
      return "running";
    case MatchState::over:
      return "over";
  }
  return "?";
}

namespace {

using geometry::Pose;
using geometry::Vec2;

// The planner sees a tracked robot as the capsule it sweeps over this long: a way round it
// that it is about to drive into is no way.
constexpr double kPlannerSweep_s = 1.0;

// Service: the robot counts as at rest (set_pose, set_shape at rest) below this wheel speed.
constexpr double kAtRest_mm_s = 5.0;
// Service: the ETA's speed floor (a goal that has not yet got going).
constexpr double kEtaFloor_mm_s = 200.0;

// The loop's state between cycles, and its steps. Built once per run (allocates, may throw);
// cycle() never allocates (the finishing message aside) and never throws.
class MissionLoop {
 public:
  explicit MissionLoop(const RunSetup& setup)
      : setup_(setup),
        params_(setup.params),
        service_(setup.service),
        geometry_(make_geometry(setup)),
        shapes_(geometry_ ? &geometry_->shapes() : setup.shapes),
        shape_(first_shape(setup)),
        shape_name_(setup.service != nullptr ? &setup.initial_shape
                                             : &setup.mission.legs.front().shape),
        limits_(limits_of(setup.bundle->map.robot)),
        controller_(shape_->world, limits_, params_.controller),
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
    if (geometry_) start_leg(geometry_->leg(0), 0.0);
    if (service_ != nullptr) shape_names_ = shapes_->names();
    match_ = setup.match_s > 0 ? MatchState::waiting : MatchState::none;
    last_position_ =
        setup.truth != nullptr ? setup.truth->true_pose().position() : setup.start.position();
    last_estimate_ = setup.start.position();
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
  static std::optional<MissionGeometry> make_geometry(const RunSetup& setup) {
    if (setup.service != nullptr) {
      if (setup.shapes == nullptr) throw Error("the service needs the shapes' runtimes");
      return std::nullopt;
    }
    if (setup.mission.legs.empty()) throw Error("the mission has no goals");
    return std::optional<MissionGeometry>(std::in_place, *setup.bundle, setup.mission, setup.start,
                                          setup.params);
  }
  ShapeRuntime* first_shape(const RunSetup& setup) {
    if (geometry_) return &geometry_->leg_shape(0);
    ShapeRuntime* s = shapes_->find(setup.initial_shape);
    if (s == nullptr) throw Error("the bundle has no robot shape '" + setup.initial_shape + "'");
    return s;
  }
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
    if (service_ != nullptr && outcome != RunOutcome::interrupted) return;
    finished_ = true;
    report_.outcome = outcome;
    // A service ends when told to (a signal): that is its normal end, unless the drives died.
    if (service_ != nullptr) {
      report_.outcome = drives_stopped_ ? RunOutcome::drive_fault : RunOutcome::reached;
    }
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
  /// Starts following `leg` (a mission's or one the service prepared).
  void start_leg(const PreparedLeg& leg, double t_s) {
    current_ = &leg;
    shape_ = leg.shape;
    // The name outlives the leg: a service's leg is freed once done, the shape stays.
    shape_name_ = service_ != nullptr ? stable_name(leg.leg.shape) : &leg.leg.shape;
    follower_.start(leg.leg, *leg.shape, leg.grid(), t_s, &leg.dock);
    goal_started_s_ = t_s;
    goal_travel_mm_ = 0.0;
  }
  /// The ShapeSet's copy of a shape name (no allocation).
  const std::string* stable_name(const std::string& name) const {
    for (const std::string& n : shape_names_) {
      if (n == name) return &n;
    }
    return &setup_.initial_shape;
  }
  /// Service: the commands that arrived since the last cycle (before the leg follower's step).
  void serve(double t_s, const estimate::PoseEstimate& estimate, bool at_rest);
  /// Service: the start and emergency-stop inputs on the bus.
  void read_signals(double t_s) {
    if (setup_.signals->estop() && !estop_) {
      if (current_ != nullptr) fail_goal(t_s, FailReason::estop, "emergency stop (input)");
      estop_ = true;
      emit(LoopEventKind::estop_input, -1, t_s, "emergency stop input: stopped for good");
    }
    if (setup_.signals->take_start() && match_ == MatchState::waiting) {
      match_ = MatchState::running;
      match_start_s_ = t_s;
      emit(LoopEventKind::match_started, -1, t_s, "the match clock started (start input)");
    }
  }
  /// Service: the current goal ended (not reached); the robot holds still from now on.
  void fail_goal(double t_s, FailReason reason, const char* message);
  void emit(LoopEventKind kind, std::int64_t id, double t_s, const char* message = "") {
    LoopEvent e;
    e.kind = kind;
    e.id = id;
    e.t_s = t_s;
    std::snprintf(e.message, sizeof e.message, "%s", message);
    service_->emit(e);
  }
  /// Service: the status snapshot, only while a client is connected.
  void publish(double t_s, const estimate::PoseEstimate& estimate, dwa::WheelSpeeds measured,
               const char* status);
  /// Travelled path, true clearance, the log row.
  void book(double t_s, const estimate::PoseEstimate& estimate, dwa::WheelSpeeds measured,
            dwa::WheelSpeeds sent, const char* status, double compute_ms);

  const RunSetup& setup_;
  const RunParams& params_;
  ServiceLink* service_;
  std::optional<MissionGeometry> geometry_;  ///< a mission's legs (null: the service's)
  ShapeSet* shapes_;
  ShapeRuntime* shape_;                   ///< the shape the robot has now
  const std::string* shape_name_;         ///< its name
  const PreparedLeg* current_ = nullptr;  ///< the leg being followed (null: holding still)
  std::vector<std::string> shape_names_;  ///< service: the shapes' names (stable strings)
  std::int64_t goal_id_ = -1;             ///< service: the current goal's id
  double goal_started_s_ = 0.0, goal_travel_mm_ = 0.0;
  MatchState match_ = MatchState::none;
  double match_start_s_ = 0.0;
  bool estop_ = false, drives_stopped_ = false;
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
  std::array<collision::MovingDisc, OpponentDiscs::kCapacity> discs_{}, turned_{};
  std::size_t disc_count_ = 0, turned_count_ = 0;
  std::array<sensing::Message, 16> inbox_{};
  std::array<estimate::Detection, sensing::kMaxRobots> detections_{};
  double margin_mm_ = 0.0;
  double sigma_mm_ = 0.0;  ///< the estimate's 1-σ position radius while localised (else 0)
  std::optional<trajectory::Writer> log_;
  RunReport report_;
  std::size_t leg_index_ = 0;
  Vec2 last_position_;
  Vec2 last_estimate_;
  bool finished_ = false, touching_ = false;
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
  disc_count_ = turned_count_ = 0;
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
    // And turned round now (LegInput::turned), when it moves.
    if (std::hypot(k.vx_mm_s, k.vy_mm_s) >= kTurnedSpeed_mm_s) {
      turned_[turned_count_++] = discs_[disc_count_ - 1].turned_round(collision::kTurnedRoundFor_s);
    }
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
    if (service_ != nullptr && !drives_stopped_) {
      drives_stopped_ = true;
      if (current_ != nullptr) fail_goal(t, FailReason::drive_fault, text);
      emit(LoopEventKind::drives_stopped, -1, t, text);
    }
    finish(RunOutcome::drive_fault, text);
  }
  if (service_ != nullptr) {
    const bool at_rest =
        std::max(std::abs(measured.left_mm_s), std::abs(measured.right_mm_s)) < kAtRest_mm_s;
    if (setup_.signals != nullptr) read_signals(t);
    if (service_->has_command()) serve(t, estimate, at_rest);
    // The match time is over: zero from this very cycle on, whatever arrives.
    if (match_ == MatchState::running && t - match_start_s_ >= setup_.match_s - 1e-9) {
      match_ = MatchState::over;
      if (current_ != nullptr) fail_goal(t, FailReason::match_over, "the match time is over");
      emit(LoopEventKind::match_over, -1, t, "the match time is over: stopped for good");
    }
  }
  const bool may_move = !estop_ && match_ != MatchState::over && !finished_;
  if (decision.mode == drive::SupervisorMode::running && may_move && current_ != nullptr) {
    command = follow(
        t, est, in_flight_.count() > 0 ? measured : in_flight_.lag_free(measured, limits_), status);
  } else if (service_ != nullptr && decision.mode == drive::SupervisorMode::running) {
    status = estop_ ? "estop" : match_ == MatchState::over ? "match-over" : "idle";
  }
  // Send what the supervisor allows; what went out joins the commands in flight.
  const drive::CycleReport sent = session_.apply(command.left_mm_s, command.right_mm_s);
  const dwa::WheelSpeeds out{sent.sent_left_mm_s, sent.sent_right_mm_s};
  in_flight_.push(out);
  const double compute_ms = thread_cpu_ms() - compute_start_ms;
  report_.worst_cycle_ms = std::max(report_.worst_cycle_ms, compute_ms);
  ++report_.cycles;
  book(t, estimate, measured, out, status, compute_ms);
  if (service_ != nullptr && service_->client_connected()) publish(t, estimate, measured, status);

  if (decision.mode == drive::SupervisorMode::done) return false;
  // Zero went out this cycle; one more, then report.
  if (decision.mode == drive::SupervisorMode::stopped && service_ == nullptr &&
      ++stopped_cycles_ >= 2) {
    return false;
  }
  report_.time_s = t;
  return true;
}

dwa::WheelSpeeds MissionLoop::follow(double t, const Pose& est, dwa::WheelSpeeds measured,
                                     const char*& status) {
  LegInput in{t, est, measured, {}, seen_.for_planner()};
  if (tracking_) {
    in.discs = std::span<const collision::MovingDisc>(discs_.data(), disc_count_);
    in.turned = std::span<const collision::MovingDisc>(turned_.data(), turned_count_);
  } else {
    in.moving = seen_.for_controller();
  }
  in.margin_mm = margin_mm_;
  in.sigma_mm = sigma_mm_;
  const LegStep step = follower_.step(in);
  if (step.status != nullptr) status = step.status;
  report_.shortest_mm += step.first_path_mm;
  if (service_ != nullptr) {
    switch (step.event) {
      case LegEvent::driving:
        break;
      case LegEvent::reached: {
        ++report_.legs_reached;
        LoopEvent e;
        e.kind = LoopEventKind::reached;
        e.id = goal_id_;
        e.t_s = t;
        e.pose = est;
        e.value = geometry::distance(est.position(), current_->leg.goal.position());
        service_->emit(e);
        current_ = nullptr;
        goal_id_ = -1;
        service_->hold(0);
        break;
      }
      case LegEvent::timed_out:
        fail_goal(t, step.blocked ? FailReason::blocked : FailReason::timed_out, step.message);
        break;
      case LegEvent::no_path:
        fail_goal(t, FailReason::no_path, step.message);
        break;
    }
    return step.command;
  }
  switch (step.event) {
    case LegEvent::driving:
      break;
    case LegEvent::reached:
      ++report_.legs_reached;
      if (++leg_index_ == geometry_->size()) {
        finish(RunOutcome::reached, "reached");
      } else {
        start_leg(geometry_->leg(leg_index_), t);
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

void MissionLoop::fail_goal(double t, FailReason reason, const char* message) {
  LoopEvent e;
  e.kind = LoopEventKind::failed;
  e.id = goal_id_;
  e.reason = reason;
  e.t_s = t;
  std::snprintf(e.message, sizeof e.message, "%s", message);
  service_->emit(e);
  ++report_.goals_failed;
  current_ = nullptr;
  goal_id_ = -1;
  service_->hold(0);
}

void MissionLoop::serve(double t, const estimate::PoseEstimate& estimate, bool at_rest) {
  ServiceCommand c;
  while (service_->next_command(c)) {
    const bool over = match_ == MatchState::over;
    // What no command may undo: the emergency stop, the end of the match, dead drives.
    const char* refusal = estop_            ? "the emergency stop is on"
                          : over            ? "the match time is over"
                          : drives_stopped_ ? "the drives are stopped"
                                            : nullptr;
    switch (c.kind) {
      case ServiceCommandKind::go: {
        if (refusal == nullptr && match_ == MatchState::waiting) {
          refusal = "the match has not started";
        }
        if (refusal != nullptr) {
          service_->taken(c.seq);
          emit(LoopEventKind::rejected, c.id, t, refusal);
          break;
        }
        if (current_ != nullptr) {
          char text[80];
          std::snprintf(text, sizeof text, "superseded by goal %lld",
                        static_cast<long long>(c.goal_id));
          fail_goal(t, FailReason::superseded, text);
        }
        goal_id_ = c.goal_id;
        start_leg(*c.leg, t);
        service_->hold(c.seq);
        LoopEvent e;
        e.kind = LoopEventKind::started;
        e.id = c.goal_id;
        e.t_s = t;
        e.pose = c.leg->leg.goal;
        service_->emit(e);
        break;
      }
      case ServiceCommandKind::reshape: {
        if (refusal != nullptr || current_ == nullptr || goal_id_ != c.goal_id) {
          service_->taken(c.seq);
          emit(LoopEventKind::rejected, c.id, t,
               refusal != nullptr ? refusal : "the goal it was for has ended");
          break;
        }
        // Checked again here, where the robot is now: the outline must not overlap anything.
        if (collision::footprint_touches(c.leg->shape->world, estimate.pose)) {
          service_->taken(c.seq);
          char text[200];
          std::snprintf(text, sizeof text,
                        "shape '%s' does not fit where the robot stands now (%.0f, %.0f)",
                        c.leg->leg.shape.c_str(), estimate.pose.x_mm, estimate.pose.y_mm);
          emit(LoopEventKind::rejected, c.id, t, text);
          break;
        }
        const double started_s = goal_started_s_;
        const double travel_mm = goal_travel_mm_;
        start_leg(*c.leg, t);
        goal_started_s_ = started_s;
        goal_travel_mm_ = travel_mm;
        service_->hold(c.seq);
        emit(LoopEventKind::shape_set, c.id, t, shape_name_->c_str());
        break;
      }
      case ServiceCommandKind::set_shape:
        if (refusal != nullptr && !over) {
          emit(LoopEventKind::rejected, c.id, t, refusal);
        } else if (current_ != nullptr) {
          emit(LoopEventKind::rejected, c.id, t,
               "a goal is being followed: its shape changes with the goal");
        } else if (collision::footprint_touches(c.shape->world, estimate.pose)) {
          char text[200];
          std::snprintf(text, sizeof text,
                        "shape '%s' does not fit where the robot stands now (%.0f, %.0f)",
                        c.shape_name, estimate.pose.x_mm, estimate.pose.y_mm);
          emit(LoopEventKind::rejected, c.id, t, text);
        } else {
          shape_ = c.shape;
          shape_name_ = stable_name(c.shape_name);
          emit(LoopEventKind::shape_set, c.id, t, c.shape_name);
        }
        break;
      case ServiceCommandKind::cancel:
        if (current_ == nullptr || (c.goal_id >= 0 && c.goal_id != goal_id_)) {
          emit(LoopEventKind::rejected, c.id, t, "no such goal is being followed");
        } else {
          fail_goal(t, FailReason::cancelled, "cancelled");
          emit(LoopEventKind::done, c.id, t, "cancelled");
        }
        break;
      case ServiceCommandKind::stop:
        if (current_ != nullptr) fail_goal(t, FailReason::cancelled, "stopped");
        emit(LoopEventKind::done, c.id, t, "stopped");
        break;
      case ServiceCommandKind::set_pose:
        if (current_ != nullptr || !at_rest) {
          emit(LoopEventKind::rejected, c.id, t, "set_pose needs the robot at rest, with no goal");
        } else if (match_ == MatchState::running || over) {
          emit(LoopEventKind::rejected, c.id, t, "set_pose is for before the match");
        } else {
          filter_.reset(c.pose, t);
          in_flight_ = CommandsInFlight(params_.latency_compensation_s, limits_.cycle_s);
          if (setup_.placer != nullptr) setup_.placer->place(c.pose);
          emit(LoopEventKind::done, c.id, t, "pose set");
        }
        break;
      case ServiceCommandKind::start_match:
        if (match_ != MatchState::waiting) {
          emit(LoopEventKind::rejected, c.id, t,
               match_ == MatchState::none ? "no match clock (nav-run --match-s)"
                                          : "the match has already started");
        } else {
          match_ = MatchState::running;
          match_start_s_ = t;
          emit(LoopEventKind::match_started, c.id, t, "the match clock started");
        }
        break;
      case ServiceCommandKind::estop:
        if (current_ != nullptr) fail_goal(t, FailReason::estop, "emergency stop");
        estop_ = true;
        emit(LoopEventKind::done, c.id, t, "emergency stop: stopped for good");
        break;
      case ServiceCommandKind::strategy_lost:
        if (c.stop_on_loss && current_ != nullptr) {
          fail_goal(t, FailReason::strategy_lost, "the strategy disconnected or fell silent");
        }
        break;
    }
  }
}

void MissionLoop::publish(double t, const estimate::PoseEstimate& estimate,
                          dwa::WheelSpeeds measured, const char* status) {
  LoopStatus s;
  s.t_s = t;
  s.pose = estimate.pose;
  s.sigma_mm = estimate.sigma_position_mm;
  s.sigma_theta_rad = estimate.sigma_theta_rad;
  s.localisation = estimate::to_string(estimate.status);
  s.state = status;
  s.speed_mm_s = 0.5 * (measured.left_mm_s + measured.right_mm_s);
  s.moving = std::max(std::abs(measured.left_mm_s), std::abs(measured.right_mm_s)) >= kAtRest_mm_s;
  s.goal_id = current_ != nullptr ? goal_id_ : -1;
  if (current_ != nullptr) {
    s.goal_elapsed_s = t - goal_started_s_;
    s.remaining_mm = follower_.remaining_mm(estimate.pose.position());
    const double mean_mm_s =
        s.goal_elapsed_s > 0 ? goal_travel_mm_ / s.goal_elapsed_s : kEtaFloor_mm_s;
    s.eta_s = s.remaining_mm / std::max(mean_mm_s, kEtaFloor_mm_s);
  }
  s.shape = shape_name_->c_str();
  s.match = match_;
  s.match_elapsed_s = match_ == MatchState::running ? t - match_start_s_
                      : match_ == MatchState::over  ? setup_.match_s
                                                    : 0.0;
  s.estop = estop_;
  s.drives_stopped = drives_stopped_;
  s.tracks = static_cast<int>(tracking_ ? tracker_.size() : 0);
  s.cycle = static_cast<std::uint64_t>(report_.cycles);
  service_->publish(s);
}

void MissionLoop::book(double t, const estimate::PoseEstimate& estimate, dwa::WheelSpeeds measured,
                       dwa::WheelSpeeds sent, const char* status, double compute_ms) {
  const sim::GroundTruth* truth = setup_.truth;
  const Pose shown = truth != nullptr ? truth->true_pose() : estimate.pose;
  report_.path_length_mm += geometry::distance(shown.position(), last_position_);
  last_position_ = shown.position();
  goal_travel_mm_ += geometry::distance(estimate.pose.position(), last_estimate_);
  last_estimate_ = estimate.pose.position();
  const ShapeRuntime& shape = *shape_;
  if (truth != nullptr) {
    const double c = true_clearance_mm(shape.exact, shown, truth_);
    report_.min_clearance_mm =
        std::isnan(report_.min_clearance_mm) ? c : std::min(report_.min_clearance_mm, c);
    if (c <= 0.0) {
      if (service_ != nullptr && current_ != nullptr && !touching_) {
        fail_goal(t, FailReason::collision, "collision: the robot touched an obstacle");
      }
      if (service_ != nullptr && !touching_) ++report_.contacts;
      touching_ = c <= 0.0;
      finish(RunOutcome::collision, "collision: the robot touched an obstacle");
    } else {
      touching_ = false;
    }
  }
  if (!log_) return;
  trajectory::RowView row;
  row.t_s = t;
  row.pose = shown;
  row.v_left_mm_s = truth != nullptr ? truth->wheel_speed_mm_s(0) : measured.left_mm_s;
  row.v_right_mm_s = truth != nullptr ? truth->wheel_speed_mm_s(1) : measured.right_mm_s;
  row.cmd_left_mm_s = sent.left_mm_s;
  row.cmd_right_mm_s = sent.right_mm_s;
  row.shape = shape_name_->c_str();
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
  if (setup.service != nullptr) {
    char text[200];
    std::snprintf(text, sizeof text, "served: %d goals reached, %d failed", report.legs_reached,
                  report.goals_failed);
    report.message = text;
  } else if (report.outcome == RunOutcome::reached) {
    char text[200];
    std::snprintf(text, sizeof text, "reached %d of %zu goals", report.legs_reached,
                  setup.mission.legs.size());
    report.message = text;
  }
  return report;
}

}  // namespace nav::run
