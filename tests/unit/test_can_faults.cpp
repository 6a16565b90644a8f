// Fault injection on the bus, in-process and in simulated time: nav-run's loop (run_mission)
// with the host's drives on one end of a loopback bus wrapped in a FaultyBus, two simulated
// drives (heartbeat, feedback, command watchdog) and the robot model on the other, on the
// Eurobot table: ODrive axes, and (issue #19) CiA 402 drives and mapped drives. Each fault has its
// safe reaction asserted: zero on both wheels within a few cycles of the fault being visible, pose
// integration stopped, the run reported as a drive fault with the reason, the wheels at rest, and
// no contact (exact check of the true poses). Benign faults (duplicates, small delays, a few drops)
// must not stop the run.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "nav/can/cia402.hpp"
#include "nav/can/cia402_sim.hpp"
#include "nav/can/drive_config.hpp"
#include "nav/can/faulty_bus.hpp"
#include "nav/can/loopback.hpp"
#include "nav/can/mapped.hpp"
#include "nav/can/odrive.hpp"
#include "nav/can/odrive_sim.hpp"
#include "nav/can/wheel_drives.hpp"
#include "nav/map/build.hpp"
#include "nav/map/load.hpp"
#include "nav/planning/artefacts.hpp"
#include "nav/run/runner.hpp"
#include "nav/sim/model_drives.hpp"
#include "nav/sim/robot_model.hpp"
#include "nav/trajectory/log.hpp"
#include "test_support.hpp"
#include "true_contact.hpp"

using namespace nav;
using can::MonoTime;

namespace {

constexpr double kStepS = 0.001;  // drive-side simulation step

// Simulated time (sim::model_time) back to seconds.
double seconds_of(MonoTime t) { return can::seconds(t.time_since_epoch()); }

const map::Bundle& eurobot() {
  static const map::Bundle bundle = [] {
    map::Map m = map::load_map_file(test::source_path("maps/eurobot.yaml"));
    m.goals.clear();  // coordinate goals: no NF grids to build
    map::Bundle b = map::build_bundle(m, "maps/eurobot.yaml", "");
    planning::add_planning_artefacts(b);
    return b;
  }();
  return bundle;
}

// Records what the host sends (before the faults): the velocity setpoints per wheel with time,
// in the protocol's units (ODrive rev/s, CiA 402 0x60FF units, mapped mm/s).
class SpyBus final : public can::Bus {
 public:
  struct Setpoint {
    double t_s;
    int wheel;
    double value;
  };
  SpyBus(can::Bus& inner, const can::DriveConfig& config, std::function<double()> now_s)
      : inner_(inner), config_(config), now_s_(now_s) {
    if (config.protocol == can::DriveProtocolKind::mapped) {
      decoder_ = std::make_unique<can::mapped::SimulatedDrives>(config, 0.0);
    }
    sent.reserve(100000);
  }
  can::SendStatus try_send(const can::CanFrame& f) noexcept override {
    for (int i = 0; i < 2; ++i) {
      const int node = config_.drives[static_cast<std::size_t>(i)].node;
      float v = 0, torque = 0;
      std::uint16_t cw = 0;
      std::int32_t units = 0;
      switch (config_.protocol) {
        case can::DriveProtocolKind::odrive:
          if (can::odrive::decode_set_input_vel(f, v, torque) && can::odrive::node_of(f.id) == node)
            sent.push_back({now_s_(), i, v});
          break;
        case can::DriveProtocolKind::cia402:
          if (can::cia402::decode_rpdo1(f, node, cw, units))
            sent.push_back({now_s_(), i, units * 1.0});
          break;
        case can::DriveProtocolKind::mapped:
          if ((decoder_->handle(f, {}) & (1U << i)) != 0)
            sent.push_back({now_s_(), i, decoder_->setpoint_mm_s(static_cast<can::Wheel>(i))});
          break;
      }
    }
    return inner_.try_send(f);
  }
  void poll(can::Duration timeout, can::RxBatch& out) noexcept override {
    inner_.poll(timeout, out);
  }
  int fd() const noexcept override { return inner_.fd(); }
  const std::string& name() const noexcept override { return inner_.name(); }
  std::vector<Setpoint> sent;

 private:
  can::Bus& inner_;
  can::DriveConfig config_;
  std::unique_ptr<can::mapped::SimulatedDrives> decoder_;  // the mapped setpoint layout
  std::function<double()> now_s_;
};

// The drives' side of one protocol: frames in, each wheel's setpoint (mm/s at the wheel) out,
// the measured travel and speed in, the frames that are due sent.
class DriveSide {
 public:
  virtual ~DriveSide() = default;
  virtual void handle(const can::CanFrame& f, MonoTime t, can::Bus& bus) = 0;
  virtual void update(MonoTime t, can::Bus& bus) = 0;
  virtual double setpoint_mm_s(int wheel) const = 0;
  virtual void set_measured(int wheel, double travel_mm, double speed_mm_s) = 0;
};

class OdriveSide final : public DriveSide {
 public:
  explicit OdriveSide(const can::DriveConfig& c) {
    for (std::size_t i = 0; i < 2; ++i) {
      scales_[i] = c.scale(static_cast<can::Wheel>(i));
      axes_.emplace_back(can::odrive::SimulatedAxisOptions{
          c.drives[i].node, c.odrive.heartbeat_period_s, c.odrive.encoder_period_s, 0.1});
    }
  }
  void handle(const can::CanFrame& f, MonoTime t, can::Bus& bus) override {
    for (auto& a : axes_) a.handle(f, t, bus);
  }
  void update(MonoTime t, can::Bus& bus) override {
    for (auto& a : axes_) a.update(t, bus);
  }
  double setpoint_mm_s(int w) const override {
    const auto i = static_cast<std::size_t>(w);
    return scales_[i].to_wheel_mm_s(axes_[i].velocity_setpoint_rev_s());
  }
  void set_measured(int w, double travel_mm, double speed_mm_s) override {
    const auto i = static_cast<std::size_t>(w);
    axes_[i].set_measured(travel_mm / scales_[i].mm_per_motor_rev,
                          speed_mm_s / scales_[i].mm_per_motor_rev);
  }
  std::vector<can::odrive::SimulatedAxis> axes_;
  std::array<can::WheelScale, 2> scales_{};
};

class Cia402Side final : public DriveSide {
 public:
  explicit Cia402Side(const can::DriveConfig& c) : units_(c.cia402) {
    for (std::size_t i = 0; i < 2; ++i) {
      scales_[i] = c.scale(static_cast<can::Wheel>(i));
      drives_.emplace_back(can::cia402::SimulatedDriveOptions{c.drives[i].node, 0.1});
    }
  }
  void handle(const can::CanFrame& f, MonoTime t, can::Bus& bus) override {
    for (auto& d : drives_) d.handle(f, t, bus);
  }
  void update(MonoTime t, can::Bus& bus) override {
    for (auto& d : drives_) d.update(t, bus);
  }
  double setpoint_mm_s(int w) const override {
    const auto i = static_cast<std::size_t>(w);
    return scales_[i].to_wheel_mm_s(drives_[i].velocity_setpoint() /
                                    units_.velocity_units_per_rev_s);
  }
  void set_measured(int w, double travel_mm, double speed_mm_s) override {
    const auto i = static_cast<std::size_t>(w);
    drives_[i].set_measured(
        static_cast<std::int32_t>(
            std::lround(travel_mm / scales_[i].mm_per_motor_rev * units_.position_units_per_rev)),
        static_cast<std::int32_t>(std::lround(speed_mm_s / scales_[i].mm_per_motor_rev *
                                              units_.velocity_units_per_rev_s)));
  }
  std::vector<can::cia402::SimulatedDrive> drives_;
  std::array<can::WheelScale, 2> scales_{};
  can::Cia402Config units_;
};

class MappedSide final : public DriveSide {
 public:
  explicit MappedSide(const can::DriveConfig& c) : drives_(c, 0.1) {}
  void handle(const can::CanFrame& f, MonoTime t, can::Bus&) override { drives_.handle(f, t); }
  void update(MonoTime t, can::Bus& bus) override { drives_.update(t, bus); }
  double setpoint_mm_s(int w) const override {
    return drives_.setpoint_mm_s(static_cast<can::Wheel>(w));
  }
  void set_measured(int w, double travel_mm, double speed_mm_s) override {
    // A controller that reboots counts its travel from zero again.
    drives_.set_measured(static_cast<can::Wheel>(w),
                         travel_mm - travel_origin_mm_[static_cast<std::size_t>(w)], speed_mm_s);
    last_travel_mm_[static_cast<std::size_t>(w)] = travel_mm;
  }
  void reboot(int w) {
    travel_origin_mm_[static_cast<std::size_t>(w)] = last_travel_mm_[static_cast<std::size_t>(w)];
  }
  can::mapped::SimulatedDrives drives_;
  std::array<double, 2> travel_origin_mm_{0, 0}, last_travel_mm_{0, 0};
};

std::unique_ptr<DriveSide> make_drive_side(const can::DriveConfig& c) {
  switch (c.protocol) {
    case can::DriveProtocolKind::odrive:
      return std::make_unique<OdriveSide>(c);
    case can::DriveProtocolKind::cia402:
      return std::make_unique<Cia402Side>(c);
    case can::DriveProtocolKind::mapped:
      return std::make_unique<MappedSide>(c);
  }
  return nullptr;
}

struct Row {
  double t_s, x, y, theta, v_left, v_right, cmd_left, cmd_right, est_x, est_y, est_theta;
  std::string status;
};

std::vector<Row> parse_log(const std::string& text) {
  std::vector<Row> rows;
  for (const trajectory::Row& r : trajectory::parse_csv(text, "run.csv").rows) {
    const geometry::Pose e = r.est.value_or(geometry::Pose{NAN, NAN, NAN});
    rows.push_back({r.t_s, r.pose.x_mm, r.pose.y_mm, r.pose.theta_rad, r.v_left_mm_s,
                    r.v_right_mm_s, r.cmd_left_mm_s.value_or(NAN), r.cmd_right_mm_s.value_or(NAN),
                    e.x_mm, e.y_mm, e.theta_rad, r.status});
  }
  return rows;
}

// The drives' side in simulated time: each control period is 1 ms steps of: the axes take the
// frames that arrived, the robot model follows their setpoints, the axes report and send what is
// due. A script runs at every step (the faults, at their times).
class CanSimRobot final : public run::CycleClock {
 public:
  CanSimRobot(const can::DriveConfig& config, const geometry::Pose& start)
      : config_(config), model_(model_params(), start) {
    can::LoopbackOptions lo;
    lo.clock = [this] { return sim::model_time(model_); };
    auto [host, drives] = can::make_loopback_pair(lo);
    host_end_ = std::move(host);
    drive_end_ = std::move(drives);
    side_ = make_drive_side(config);
  }

  can::MonoTime now() override { return sim::model_time(model_); }
  void next_cycle(double cycle_s) override { advance(cycle_s); }

  void advance(double duration_s) {
    const int steps = static_cast<int>(std::lround(duration_s / kStepS));
    for (int k = 0; k < steps; ++k) {
      if (script) script(model_.time_s());
      const MonoTime t = now();
      drive_end_->poll(can::Duration{0}, batch_);
      for (std::size_t f = 0; f < batch_.frame_count; ++f) {
        side_->handle(batch_.frames[f], t, *drive_end_);
      }
      const std::array<double, 2> sp{side_->setpoint_mm_s(0), side_->setpoint_mm_s(1)};
      if (sp != commanded_) {
        model_.command(sp[0], sp[1]);
        commanded_ = sp;
      }
      model_.advance(kStepS);
      for (int w = 0; w < 2; ++w)
        side_->set_measured(w, model_.encoder_mm(w), model_.wheel_speed_mm_s(w));
      side_->update(now(), *drive_end_);
    }
  }

  double time_s() const { return model_.time_s(); }
  can::Bus& host_end() { return *host_end_; }
  sim::RobotModel& model() { return model_; }
  const sim::RobotModel& model() const { return model_; }
  can::odrive::SimulatedAxis& axis(int i) {
    return dynamic_cast<OdriveSide&>(*side_).axes_[static_cast<std::size_t>(i)];
  }
  can::cia402::SimulatedDrive& cia402_drive(int i) {
    return dynamic_cast<Cia402Side&>(*side_).drives_[static_cast<std::size_t>(i)];
  }
  MappedSide& mapped() { return dynamic_cast<MappedSide&>(*side_); }
  can::Bus& drive_end() { return *drive_end_; }
  std::function<void(double t_s)> script;

 private:
  static sim::RobotModelParams model_params() {
    const map::Robot& r = eurobot().map.robot;
    sim::RobotModelParams p;
    p.wheel_base_mm = r.wheel_base_mm;
    p.max_wheel_speed_mm_s = r.max_wheel_speed_mm_s;
    p.max_wheel_accel_mm_s2 = r.max_wheel_accel_mm_s2;
    p.ticks_per_mm = 20.0;
    p.slip_stddev = 0.005;
    p.seed = 5;
    return p;
  }

  can::DriveConfig config_;
  sim::RobotModel model_;
  std::unique_ptr<can::Bus> host_end_, drive_end_;
  std::unique_ptr<DriveSide> side_;
  std::array<double, 2> commanded_{0.0, 0.0};
  can::RxBatch batch_;
};

// One run start -> target across the table (about 4 s) over CAN with the given faults.
struct FaultRun {
  can::DriveConfig config;
  geometry::Pose start{400, 500, 0};
  CanSimRobot robot{config, start};
  can::FaultyBus faulty;
  SpyBus spy;
  std::unique_ptr<can::BusWheelDrives> drives;
  run::RunReport report;
  std::string log;
  std::vector<Row> rows;
  test::ContactSummary contacts;
  double cycle_s = eurobot().map.robot.cycle_s;

  explicit FaultRun(const can::FaultOptions& faults = {},
                    const char* drives_file = "config/drives-odrive.yaml")
      : config(can::load_drive_config_file(test::source_path(drives_file))),
        faulty(robot.host_end(), with_clock(faults)),
        spy(faulty, config, [this] { return robot.time_s(); }),
        drives(can::make_wheel_drives(spy, config)) {}

  can::FaultOptions with_clock(can::FaultOptions o) {
    o.clock = [this] { return robot.now(); };
    return o;
  }

  void run(double time_limit_s = 20.0) {
    run::RunSetup setup;
    setup.bundle = &eurobot();
    run::Leg leg;
    leg.goal = {2600, 500, std::numbers::pi};
    setup.mission.legs.push_back(leg);
    setup.start = start;
    setup.params.controller.ranking = dwa::Ranking::dwa;
    setup.params.controller.sampler.kind = dwa::SamplerKind::radial;
    setup.params.time_limit_s = time_limit_s;
    setup.drives = drives.get();
    setup.clock = &robot;
    setup.truth = &robot.model();
    setup.supervisor = can::supervisor_limits(config);
    std::ostringstream out;
    setup.log = &out;
    report = run::run_mission(setup);
    log = out.str();
    rows = parse_log(log);
    if (const char* dir = std::getenv("NAV_FAULT_LOG_DIR")) {  // for a look at a failure
      std::ofstream(std::string(dir) + "/" +
                    ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".csv")
          << log;
    }
    std::istringstream in(log);
    contacts = test::check_log_contacts(eurobot().map, in);
    // The run is over; the drives' side goes on (zero or the drives' watchdog stops them).
    robot.advance(1.0);
  }

  // The first cycle at or after t_s whose status is `status`.
  const Row* first(const std::string& status, double from_s = 0.0) const {
    for (const Row& r : rows) {
      if (r.t_s >= from_s - 1e-9 && r.status == status) return &r;
    }
    return nullptr;
  }
};

// The safe reaction to a fault that became visible to the host at `visible_s`: the supervisor
// stopped within `cycles` cycles, zero went out on both wheels from then on (and nothing else
// was sent after it), the estimate froze, the run is a drive fault naming `reason`, the robot is
// at rest, and it touched nothing.
void expect_safe_stop(const FaultRun& r, double visible_s, const std::string& reason,
                      int cycles = 3) {
  EXPECT_EQ(r.report.outcome, run::RunOutcome::drive_fault) << r.report.message;
  EXPECT_NE(r.report.message.find(reason), std::string::npos) << r.report.message;
  const Row* stop = r.first("stopped");
  ASSERT_NE(stop, nullptr) << "never stopped: " << r.report.message;
  EXPECT_LE(stop->t_s, visible_s + cycles * r.cycle_s + 1e-9)
      << "stopped at " << stop->t_s << " s, fault visible at " << visible_s << " s";
  EXPECT_GE(stop->t_s, visible_s - r.cycle_s - 1e-9) << "stopped before the fault";
  // Zero commanded on both wheels from the stop on; the estimate no longer integrates.
  bool after = false;
  for (const Row& row : r.rows) {
    if (&row == stop) after = true;
    if (!after) continue;
    EXPECT_EQ(row.cmd_left, 0.0) << "t " << row.t_s;
    EXPECT_EQ(row.cmd_right, 0.0) << "t " << row.t_s;
    EXPECT_EQ(row.est_x, stop->est_x) << "pose integrated at t " << row.t_s;
    EXPECT_EQ(row.est_y, stop->est_y) << "pose integrated at t " << row.t_s;
  }
  int zeros[2] = {0, 0};
  for (const SpyBus::Setpoint& s : r.spy.sent) {
    if (s.t_s < stop->t_s - 1e-9) continue;
    EXPECT_EQ(s.value, 0.0) << "wheel " << s.wheel << " at t " << s.t_s;
    ++zeros[s.wheel];
  }
  EXPECT_GE(zeros[0], 1);
  EXPECT_GE(zeros[1], 1);
  // At rest a second later (zero reached the drives, or their watchdog disarmed them).
  EXPECT_EQ(r.robot.model().wheel_speed_mm_s(0), 0.0);
  EXPECT_EQ(r.robot.model().wheel_speed_mm_s(1), 0.0);
  EXPECT_EQ(r.contacts.contacts, 0)
      << "contact with " << r.contacts.first_what << " at t " << r.contacts.first_t_s;
  EXPECT_EQ(test::touched_at(eurobot().map, "default", r.robot.model().true_pose()), "");
}

// The script runs `what` once, at the first drive step at or after t_s.
std::function<void(double)> at(double t_s, std::function<void()> what) {
  auto fired = std::make_shared<bool>(false);
  return [=](double t) {
    if (!*fired && t >= t_s - 1e-9) {
      *fired = true;
      what();
    }
  };
}

}  // namespace

TEST(CanFaults, NoFaultReachesTheGoal) {
  FaultRun r;
  r.run();
  EXPECT_EQ(r.report.outcome, run::RunOutcome::reached) << r.report.message;
  EXPECT_EQ(r.contacts.contacts, 0);
  EXPECT_GT(r.contacts.poses, 100);
}

TEST(CanFaults, DuplicatesSmallDelaysAndSomeDropsStillReachTheGoal) {
  // 1 % lost, 5 % twice, 5 % up to 5 ms late, both ways. (Two encoder frames of one wheel lost
  // in a row make its odometry 30 ms old: stale with the default 3 periods, a stop by design.)
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE(seed);
    can::FaultOptions o;
    o.seed = seed;
    o.sent = {.drop = 0.01, .duplicate = 0.05, .delay = 0.05, .max_delay_s = 0.005};
    o.received = o.sent;
    FaultRun r(o);
    r.run();
    EXPECT_EQ(r.report.outcome, run::RunOutcome::reached) << r.report.message;
    EXPECT_EQ(r.contacts.contacts, 0);
    const can::FaultCounts& c = r.faulty.counts();
    EXPECT_GT(c.dropped, 5u);
    EXPECT_GT(c.duplicated, 30u);
    EXPECT_GT(c.delayed, 30u);
  }
}

TEST(CanFaults, CorruptedFramesNeverMislead) {
  // One bit flipped in 0.5 % of the frames both ways. A flipped identifier or state byte looks
  // like another command or a fault (a stop); a flipped encoder value is either a jump the
  // supervisor finds implausible (a stop) or one small enough to pass, which misleads the
  // estimate for one cycle only (the next frame undoes it). The run completes or stops safely.
  int reached = 0, stopped = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    SCOPED_TRACE(seed);
    can::FaultOptions o;
    o.seed = seed;
    o.sent.corrupt = 0.005;
    o.received.corrupt = 0.005;
    FaultRun r(o);
    r.run();
    EXPECT_GT(r.faulty.counts().corrupted, 0u);
    reached += r.report.outcome == run::RunOutcome::reached;
    stopped += r.report.outcome == run::RunOutcome::drive_fault;
    EXPECT_TRUE(r.report.outcome == run::RunOutcome::reached ||
                r.report.outcome == run::RunOutcome::drive_fault)
        << run::to_string(r.report.outcome) << ": " << r.report.message;
    EXPECT_EQ(r.contacts.contacts, 0)
        << "contact with " << r.contacts.first_what << " at t " << r.contacts.first_t_s;
    int off_in_a_row = 0;
    for (const Row& row : r.rows) {
      if (row.status == "stopped" || row.status == "shutting_down" || row.status == "done") {
        continue;  // the estimate froze, the robot brakes
      }
      off_in_a_row = std::hypot(row.est_x - row.x, row.est_y - row.y) > 50.0 ? off_in_a_row + 1 : 0;
      EXPECT_LE(off_in_a_row, 1) << "estimate off the truth at t " << row.t_s << " (" << row.status
                                 << ")";
    }
    if (r.report.outcome == run::RunOutcome::drive_fault) {
      const Row* stop = r.first("stopped");
      ASSERT_NE(stop, nullptr);
      for (const SpyBus::Setpoint& s : r.spy.sent) {
        if (s.t_s >= stop->t_s - 1e-9) {
          EXPECT_EQ(s.value, 0.0) << "t " << s.t_s;
        }
      }
    }
  }
  std::printf("corrupted frames: %d runs reached the goal, %d stopped safely\n", reached, stopped);
  EXPECT_GE(reached, 1);
  EXPECT_GE(stopped, 1);
}

TEST(CanFaults, DriveRebootMidRunStops) {
  FaultRun r;
  r.robot.script = at(2.0, [&] { r.robot.axis(1).reboot(); });
  r.run();
  // The rebooted drive's first heartbeat (IDLE, no error) goes out at once.
  expect_safe_stop(r, 2.0, "drive disarmed");
}

TEST(CanFaults, DriveRebootWhoseBootHeartbeatIsLostStops) {
  // The reboot's heartbeat is lost: for up to a heartbeat period only encoder estimates come,
  // counting from zero again. The jump must not be taken as travel.
  FaultRun r;
  const std::uint32_t hb1 =
      can::odrive::arbitration_id(r.config.drives[1].node, can::odrive::Command::heartbeat);
  r.robot.script = [&, reboot = at(2.0, [&] { r.robot.axis(1).reboot(); })](double t) {
    if (t >= 1.95 && t < 2.2) {
      r.faulty.block_received(hb1);
    } else {
      r.faulty.unblock_received();
    }
    reboot(t);
  };
  r.run();
  expect_safe_stop(r, 2.0, "implausible odometry");
}

TEST(CanFaults, BusOffStops) {
  FaultRun r;
  r.robot.script = at(2.0, [&] { r.faulty.set_bus_off(true); });
  r.run();
  // Nothing gets through any more: the drives' own watchdog (0.1 s) disarms them.
  expect_safe_stop(r, 2.0, "bus off", 2);
  EXPECT_EQ(r.robot.axis(0).state(), can::odrive::AxisState::idle);
  EXPECT_EQ(r.robot.axis(1).axis_error(), can::odrive::kErrorWatchdogTimerExpired);
}

TEST(CanFaults, HeartbeatThatStopsStops) {
  FaultRun r;
  const std::uint32_t hb0 =
      can::odrive::arbitration_id(r.config.drives[0].node, can::odrive::Command::heartbeat);
  r.robot.script = at(2.0, [&] { r.faulty.block_received(hb0); });
  r.run();
  // Stale once the last heartbeat that got through (at most a period before 2.0 s) is older
  // than 3 periods.
  const double last_s = seconds_of(r.drives->feedback().wheels[0].heartbeat_time);
  EXPECT_GE(last_s, 2.0 - r.config.odrive.heartbeat_period_s - 1e-9);
  EXPECT_LE(last_s, 2.0);
  expect_safe_stop(r, last_s + r.config.heartbeat_stale_s(), "stale heartbeat");
  EXPECT_GT(r.faulty.counts().blocked, 0u);
}

TEST(CanFaults, EncoderEstimatesThatStopStop) {
  FaultRun r;
  const std::uint32_t enc1 = can::odrive::arbitration_id(
      r.config.drives[1].node, can::odrive::Command::get_encoder_estimates);
  r.robot.script = at(2.0, [&] { r.faulty.block_received(enc1); });
  r.run();
  expect_safe_stop(r, 2.0 + r.config.odometry_stale_s(), "stale odometry");
}

// --- CiA 402 drives (config/drives-cia402.yaml: nodes 1 and 2, TPDOs every 10 ms, heartbeat
// every 100 ms, stale after 3 periods), issue #19 ---------------------------------------------

namespace {
constexpr const char* kCia402 = "config/drives-cia402.yaml";
constexpr const char* kMapped = "config/drives-mapped.yaml";
}  // namespace

TEST(CanFaultsCia402, NoFaultReachesTheGoal) {
  FaultRun r({}, kCia402);
  r.run();
  EXPECT_EQ(r.report.outcome, run::RunOutcome::reached) << r.report.message;
  EXPECT_EQ(r.contacts.contacts, 0);
}

TEST(CanFaultsCia402, FeedbackThatStopsStops) {
  FaultRun r({}, kCia402);
  const auto tpdo2 = can::cia402::kTpdo2Base + static_cast<std::uint32_t>(r.config.drives[1].node);
  r.robot.script = at(2.0, [&] { r.faulty.block_received(tpdo2); });
  r.run();
  expect_safe_stop(r, 2.0 + r.config.odometry_stale_s(), "stale odometry");
}

TEST(CanFaultsCia402, DriveRebootMidRunStops) {
  // A reset (brown-out): boot-up message, PDO mapping gone, switch on disabled.
  FaultRun r({}, kCia402);
  r.robot.script = at(2.0, [&] {
    r.robot.cia402_drive(1).handle(
        can::cia402::nmt(can::cia402::NmtCommand::reset_node, r.config.drives[1].node),
        r.robot.now(), r.robot.drive_end());
  });
  r.run();
  expect_safe_stop(r, 2.0, "drive disarmed");
}

TEST(CanFaultsCia402, HeartbeatThatStopsStops) {
  FaultRun r({}, kCia402);
  const auto hb = can::cia402::kHeartbeatBase + static_cast<std::uint32_t>(r.config.drives[0].node);
  r.robot.script = at(2.0, [&] { r.faulty.block_received(hb); });
  r.run();
  const double last_s = seconds_of(r.drives->feedback().wheels[0].heartbeat_time);
  EXPECT_GE(last_s, 2.0 - r.config.cia402.heartbeat_period_s - 1e-9);
  expect_safe_stop(r, last_s + r.config.heartbeat_stale_s(), "stale heartbeat");
}

TEST(CanFaultsCia402, BusOffStopsAndTheDrivesStopThemselves) {
  FaultRun r({}, kCia402);
  r.robot.script = at(2.0, [&] { r.faulty.set_bus_off(true); });
  r.run();
  expect_safe_stop(r, 2.0, "bus off", 2);
  // Nothing reaches the drives: their RPDO watchdog and heartbeat consumer (0x1016, written by
  // the host) take them out of operation enabled, with the reaction the host wrote (0x6007).
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(r.robot.cia402_drive(i).power_state(), can::cia402::PowerState::quick_stop_active);
    EXPECT_TRUE(r.robot.cia402_drive(i).watchdog_tripped());
  }
}

// --- mapped drives (config/drives-mapped.yaml: feedback every 10 ms, the right wheel's
// heartbeat every 100 ms) --------------------------------------------------------------------

TEST(CanFaultsMapped, NoFaultReachesTheGoal) {
  FaultRun r({}, kMapped);
  r.run();
  EXPECT_EQ(r.report.outcome, run::RunOutcome::reached) << r.report.message;
  EXPECT_EQ(r.contacts.contacts, 0);
}

TEST(CanFaultsMapped, FeedbackThatStopsStops) {
  FaultRun r({}, kMapped);
  r.robot.script = at(2.0, [&] { r.faulty.block_received(r.config.mapped.wheels[1].velocity.id); });
  r.run();
  expect_safe_stop(r, 2.0 + r.config.odometry_stale_s(), "stale odometry");
}

TEST(CanFaultsMapped, ControllerRebootMidRunStops) {
  // The left controller restarts: 10 ms without frames (well under the 30 ms staleness), then
  // its position counts from zero. The jump must not be taken as travel.
  FaultRun r({}, kMapped);
  const std::uint32_t left = r.config.mapped.wheels[0].velocity.id;
  r.robot.script = [&, reboot = at(2.01, [&] { r.robot.mapped().reboot(0); })](double t) {
    if (t >= 2.0 && t < 2.01) {
      r.faulty.block_received(left);
    } else {
      r.faulty.unblock_received();
    }
    reboot(t);
  };
  r.run();
  expect_safe_stop(r, 2.01, "implausible odometry");
}

TEST(CanFaultsMapped, HeartbeatThatStopsStops) {
  FaultRun r({}, kMapped);
  const can::SignalSpec& hb = r.config.mapped.wheels[1].heartbeat;
  r.robot.script = at(2.0, [&] { r.faulty.block_received(hb.id, can::kExtendedIdMask); });
  r.run();
  const double last_s = seconds_of(r.drives->feedback().wheels[1].heartbeat_time);
  EXPECT_GE(last_s, 2.0 - hb.period_s - 1e-9);
  expect_safe_stop(r, last_s + r.config.heartbeat_stale_s(), "stale heartbeat");
}

TEST(CanFaultsMapped, BusOffStopsAndTheDrivesStopThemselves) {
  FaultRun r({}, kMapped);
  r.robot.script = at(2.0, [&] { r.faulty.set_bus_off(true); });
  r.run();
  expect_safe_stop(r, 2.0, "bus off", 2);
  // Their command watchdog zeroed both wheels.
  EXPECT_TRUE(r.robot.mapped().drives_.watchdog_tripped(can::Wheel::left));
  EXPECT_TRUE(r.robot.mapped().drives_.watchdog_tripped(can::Wheel::right));
}
