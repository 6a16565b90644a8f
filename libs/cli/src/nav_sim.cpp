#include "nav/cli/nav_sim.hpp"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <ostream>
#include <string>

#include "default_drives.hpp"
#include "nav/can/bus_spec.hpp"
#include "nav/can/cia402_sim.hpp"
#include "nav/can/drive_config.hpp"
#include "nav/can/lossy_bus.hpp"
#include "nav/can/mapped.hpp"
#include "nav/can/odrive.hpp"
#include "nav/can/odrive_sim.hpp"
#include "nav/can/slcan.hpp"
#include "nav/core/error.hpp"
#include "nav/map/bundle.hpp"
#if NAV_OFFLINE_TOOLS
#include "nav/map/load.hpp"
#endif
#include "nav/run/runner.hpp"
#include "nav/sim/robot_model.hpp"

namespace nav::cli {
namespace {

using can::MonoClock;
using can::MonoTime;

// The two simulated drives, whatever their protocol: CAN in, each wheel's setpoint out (mm/s,
// + forward), each wheel's travel and speed in.
class SimDrives {
 public:
  virtual ~SimDrives() = default;
  /// Applies a frame; returns the wheels (bit mask, 1 left, 2 right) it was a setpoint for
  /// (what the watchdogs wait for).
  virtual unsigned handle(const can::CanFrame& f, MonoTime now, can::Bus& bus) = 0;
  virtual void update(MonoTime now, can::Bus& bus) = 0;
  virtual double setpoint_mm_s(std::size_t wheel) const = 0;
  virtual void set_measured(std::size_t wheel, double travel_mm, double speed_mm_s) = 0;
  /// The state as one word for the log and the messages; "watchdog" once the command
  /// watchdog disarmed the wheel.
  virtual const char* state(std::size_t wheel) const = 0;
  /// Node id, or the setpoint's CAN id for mapped drives.
  virtual std::uint32_t node(std::size_t wheel) const = 0;
};

class OdriveSim final : public SimDrives {
 public:
  OdriveSim(const can::DriveConfig& c, double watchdog_s)
      : axes_{can::odrive::SimulatedAxis({c.drives[0].node, c.odrive.heartbeat_period_s,
                                          c.odrive.encoder_period_s, watchdog_s}),
              can::odrive::SimulatedAxis({c.drives[1].node, c.odrive.heartbeat_period_s,
                                          c.odrive.encoder_period_s, watchdog_s})},
        scale_{c.scale(can::Wheel::left), c.scale(can::Wheel::right)},
        node_{c.drives[0].node, c.drives[1].node} {}
  unsigned handle(const can::CanFrame& f, MonoTime now, can::Bus& bus) override {
    unsigned mask = 0;
    for (std::size_t i = 0; i < 2; ++i) {
      if (axes_[i].handle(f, now, bus) && !f.rtr &&
          f.id == can::odrive::arbitration_id(node_[i], can::odrive::Command::set_input_vel))
        mask |= 1U << i;
    }
    return mask;
  }
  void update(MonoTime now, can::Bus& bus) override {
    for (auto& a : axes_) a.update(now, bus);
  }
  double setpoint_mm_s(std::size_t i) const override {
    return scale_[i].to_wheel_mm_s(axes_[i].velocity_setpoint_rev_s());
  }
  void set_measured(std::size_t i, double travel_mm, double speed_mm_s) override {
    axes_[i].set_measured(travel_mm / scale_[i].mm_per_motor_rev,
                          speed_mm_s / scale_[i].mm_per_motor_rev);
  }
  const char* state(std::size_t i) const override {
    const auto& a = axes_[i];
    if (a.state() == can::odrive::AxisState::closed_loop_control) return "closed-loop";
    if ((a.axis_error() & can::odrive::kErrorWatchdogTimerExpired) != 0) return "watchdog";
    if (a.axis_error() != 0) return "error";
    return "idle";
  }
  std::uint32_t node(std::size_t i) const override { return static_cast<std::uint32_t>(node_[i]); }

 private:
  std::array<can::odrive::SimulatedAxis, 2> axes_;
  std::array<can::WheelScale, 2> scale_;
  std::array<int, 2> node_;
};

class Cia402Sim final : public SimDrives {
 public:
  Cia402Sim(const can::DriveConfig& c, double watchdog_s, can::cia402::WatchdogReaction reaction)
      : drives_{can::cia402::SimulatedDrive({c.drives[0].node, watchdog_s, reaction}),
                can::cia402::SimulatedDrive({c.drives[1].node, watchdog_s, reaction})},
        scale_{c.scale(can::Wheel::left), c.scale(can::Wheel::right)},
        units_(c.cia402),
        node_{c.drives[0].node, c.drives[1].node} {}
  unsigned handle(const can::CanFrame& f, MonoTime now, can::Bus& bus) override {
    unsigned mask = 0;
    for (std::size_t i = 0; i < 2; ++i) {
      std::uint16_t cw = 0;
      std::int32_t v = 0;
      if (drives_[i].handle(f, now, bus) && can::cia402::decode_rpdo1(f, node_[i], cw, v))
        mask |= 1U << i;
    }
    return mask;
  }
  void update(MonoTime now, can::Bus& bus) override {
    for (auto& d : drives_) d.update(now, bus);
  }
  double setpoint_mm_s(std::size_t i) const override {
    return scale_[i].to_wheel_mm_s(static_cast<double>(drives_[i].velocity_setpoint()) /
                                   units_.velocity_units_per_rev_s);
  }
  void set_measured(std::size_t i, double travel_mm, double speed_mm_s) override {
    const double rev = travel_mm / scale_[i].mm_per_motor_rev;
    const double rev_s = speed_mm_s / scale_[i].mm_per_motor_rev;
    drives_[i].set_measured(to_i32(rev * units_.position_units_per_rev),
                            to_i32(rev_s * units_.velocity_units_per_rev_s));
  }
  const char* state(std::size_t i) const override {
    const can::cia402::PowerState p = drives_[i].power_state();
    if (drives_[i].watchdog_tripped() && p != can::cia402::PowerState::operation_enabled)
      return "watchdog";
    return can::cia402::to_string(p);
  }
  std::uint32_t node(std::size_t i) const override { return static_cast<std::uint32_t>(node_[i]); }

 private:
  static std::int32_t to_i32(double v) {
    const double r = std::round(v);
    if (!(r > -2147483648.0)) return INT32_MIN;
    if (!(r < 2147483647.0)) return INT32_MAX;
    return static_cast<std::int32_t>(r);
  }
  std::array<can::cia402::SimulatedDrive, 2> drives_;
  std::array<can::WheelScale, 2> scale_;
  can::Cia402Config units_;
  std::array<int, 2> node_;
};

class MappedSim final : public SimDrives {
 public:
  MappedSim(const can::DriveConfig& c, double watchdog_s)
      : drives_(c, watchdog_s),
        node_{c.mapped.wheels[0].setpoint.id, c.mapped.wheels[1].setpoint.id} {}
  unsigned handle(const can::CanFrame& f, MonoTime now, can::Bus&) override {
    return drives_.handle(f, now);
  }
  void update(MonoTime now, can::Bus& bus) override { drives_.update(now, bus); }
  double setpoint_mm_s(std::size_t i) const override {
    return drives_.setpoint_mm_s(static_cast<can::Wheel>(i));
  }
  void set_measured(std::size_t i, double travel_mm, double speed_mm_s) override {
    drives_.set_measured(static_cast<can::Wheel>(i), travel_mm, speed_mm_s);
  }
  const char* state(std::size_t i) const override {
    const auto w = static_cast<can::Wheel>(i);
    if (drives_.commanded(w)) return "commanded";
    return drives_.watchdog_tripped(w) ? "watchdog" : "waiting";
  }
  std::uint32_t node(std::size_t i) const override { return node_[i]; }

 private:
  can::mapped::SimulatedDrives drives_;
  std::array<std::uint32_t, 2> node_;
};

struct Options {
  std::string map, bus, drives, start, log, pty_link, cia402_reaction = "quick-stop";
  double latency_s = 0.0, ticks_per_mm = 0.0, slip = 0.0, drop_rate = 0.0;
  double duration_s = 0.0, watchdog_s = 0.1, log_period_s = 0.01, step_s = 0.001;
  long long seed = 1;
};

geometry::Pose parse_start(const std::string& text, const map::Map& m) {
  if (const map::Goal* g = m.find_goal(text)) return g->pose;
  double x = 0, y = 0, deg = 0;
  char extra = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &x, &y, &deg, &extra) != 3 || !std::isfinite(x) ||
      !std::isfinite(y) || !std::isfinite(deg)) {
    throw Error("--start '" + text + "' must be X,Y,DEG (mm, mm, degrees) or a goal of the map");
  }
  return {x, y, deg * std::numbers::pi / 180.0};
}

// A pseudo-terminal whose master end is the simulated SLCAN adapter. nav-sim keeps the slave
// open too (in raw mode), so the master never sees a hang-up when nav-run closes or reopens it.
struct Pty {
  int master = -1;
  int slave_hold = -1;
  std::string slave_path;
  std::string link;
  ~Pty() {
    if (slave_hold >= 0) ::close(slave_hold);
    if (!link.empty()) ::unlink(link.c_str());
  }
};

std::unique_ptr<can::Bus> open_pty(Pty& pty, const std::string& link) {
  const auto fail = [](const std::string& what) {
    throw Error("slcan:pty: " + what + ": " + std::strerror(errno));
  };
  pty.master = ::posix_openpt(O_RDWR | O_NOCTTY);
  if (pty.master < 0) fail("posix_openpt");
  if (::grantpt(pty.master) != 0 || ::unlockpt(pty.master) != 0) {
    ::close(pty.master);
    fail("grantpt/unlockpt");
  }
  pty.slave_path = ::ptsname(pty.master);
  pty.slave_hold = ::open(pty.slave_path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (pty.slave_hold < 0) {
    ::close(pty.master);
    fail("open " + pty.slave_path);
  }
  termios t{};
  if (::tcgetattr(pty.slave_hold, &t) == 0) {
    ::cfmakeraw(&t);
    ::tcsetattr(pty.slave_hold, TCSANOW, &t);
  }
  can::SlcanOptions so;
  so.configure_adapter = false;  // we are the adapter
  so.name = "slcan0";
  std::unique_ptr<can::Bus> bus = can::make_slcan_on_fd(pty.master, so);
  if (!link.empty()) {
    // Atomically: a temporary symlink renamed over the link, so a waiting peer never sees a
    // half-made one.
    const std::string tmp = link + ".tmp-" + std::to_string(::getpid());
    ::unlink(tmp.c_str());
    if (::symlink(pty.slave_path.c_str(), tmp.c_str()) != 0 ||
        ::rename(tmp.c_str(), link.c_str()) != 0) {
      fail("cannot make the link " + link);
    }
    pty.link = link;
  }
  return bus;
}

const char* kWheelName[2] = {"left", "right"};

int run(const Options& o, std::ostream& out, const volatile std::sig_atomic_t* interrupt) {
#if NAV_OFFLINE_TOOLS
  const map::Map m = std::filesystem::is_directory(o.map) ? map::read_bundle(o.map).map
                                                          : map::load_map_file(o.map);
#else
  if (!std::filesystem::is_directory(o.map)) {
    throw Error("'" + o.map +
                "': this runtime-only build (NAV_OFFLINE_TOOLS=OFF) reads bundle directories "
                "only; make one with nav-map build on the laptop");
  }
  const map::Map m = map::read_bundle(o.map).map;
#endif
  const geometry::Pose start = parse_start(o.start, m);
  const can::DriveConfig config =
      o.drives.empty() ? can::load_drive_config_string(kDefaultDrivesYaml, kDefaultDrivesName)
                       : can::load_drive_config_file(o.drives);
  can::cia402::WatchdogReaction reaction = can::cia402::WatchdogReaction::quick_stop;
  if (o.cia402_reaction == "fault") {
    reaction = can::cia402::WatchdogReaction::fault;
  } else if (o.cia402_reaction == "disable-voltage") {
    reaction = can::cia402::WatchdogReaction::disable_voltage;
  } else if (o.cia402_reaction != "quick-stop") {
    throw Error("--cia402-watchdog-reaction must be quick-stop, disable-voltage or fault, got '" +
                o.cia402_reaction + "'");
  }
  if (!(o.drop_rate >= 0.0 && o.drop_rate < 1.0)) throw Error("--drop-rate must be in [0, 1)");
  if (!(o.step_s > 0.0 && o.step_s <= 0.01)) throw Error("--step-s must be in (0, 0.01]");
  if (!(o.log_period_s > 0.0)) throw Error("--log-period-s must be positive");

  // The bus: nav-sim is the drives' side (and, on SLCAN, the adapter's).
  const can::BusSpec spec = can::parse_bus_spec(o.bus);
  Pty pty;
  std::unique_ptr<can::Bus> link;
  if (spec.kind == can::BusKind::udp) {
    link = can::open_udp(spec.udp);
  } else if (spec.kind == can::BusKind::slcan && spec.slcan.tty == "pty") {
    link = open_pty(pty, o.pty_link);
  } else if (spec.kind == can::BusKind::slcan) {
    can::SlcanOptions so = spec.slcan;
    so.configure_adapter = false;
    link = can::open_slcan(so);
  } else {
    throw Error("nav-sim --bus '" + o.bus +
                "': expected udp:HOST:PORT[:LOCALPORT], slcan:TTY or slcan:pty");
  }
  if (!o.pty_link.empty() && pty.master < 0) throw Error("--pty-link needs --bus slcan:pty");
  std::unique_ptr<can::LossyBus> lossy;
  if (o.drop_rate > 0.0) {
    lossy = std::make_unique<can::LossyBus>(
        *link, can::LossOptions{o.drop_rate, o.drop_rate, static_cast<std::uint64_t>(o.seed)});
  }
  can::Bus& bus = lossy ? static_cast<can::Bus&>(*lossy) : *link;

  std::unique_ptr<SimDrives> drives;
  switch (config.protocol) {
    case can::DriveProtocolKind::odrive:
      drives = std::make_unique<OdriveSim>(config, o.watchdog_s);
      break;
    case can::DriveProtocolKind::cia402:
      drives = std::make_unique<Cia402Sim>(config, o.watchdog_s, reaction);
      break;
    case can::DriveProtocolKind::mapped:
      drives = std::make_unique<MappedSim>(config, o.watchdog_s);
      break;
  }

  sim::RobotModelParams mp;
  mp.wheel_base_mm = m.robot.wheel_base_mm;
  mp.max_wheel_speed_mm_s = m.robot.max_wheel_speed_mm_s;
  mp.max_wheel_accel_mm_s2 = m.robot.max_wheel_accel_mm_s2;
  mp.latency_s = o.latency_s;
  mp.ticks_per_mm = o.ticks_per_mm;
  mp.slip_stddev = o.slip;
  mp.seed = static_cast<std::uint64_t>(o.seed);
  sim::RobotModel model(mp, start);

  std::ofstream log;
  std::string log_tmp;
  if (!o.log.empty()) {
    log_tmp = o.log + ".tmp-" + std::to_string(::getpid());
    log.open(log_tmp, std::ios::trunc);
    if (!log) throw Error(SourceLocation{o.log, 0, 0}, "cannot write the log");
    log << run::log_header() << "\n";
  }

  // "node 1" or, for mapped drives, "setpoint id 0x300".
  std::array<std::string, 2> who;
  for (std::size_t i = 0; i < 2; ++i) {
    char text[48];
    if (config.protocol == can::DriveProtocolKind::mapped) {
      std::snprintf(text, sizeof text, "setpoint id %#x", drives->node(i));
    } else {
      std::snprintf(text, sizeof text, "node %u", drives->node(i));
    }
    who[i] = text;
  }
  char line[512];
  const auto say = [&](const char* text) { out << "nav-sim: " << text << "\n" << std::flush; };
  const auto mono = [](MonoTime t) { return can::seconds(t.time_since_epoch()); };
  std::snprintf(line, sizeof line, "%s drives (%s, %s) on %s, watchdog %.3f s%s",
                can::to_string(config.protocol), who[0].c_str(), who[1].c_str(), o.bus.c_str(),
                o.watchdog_s,
                o.drop_rate > 0 ? (", dropping " + std::to_string(o.drop_rate)).c_str() : "");
  say(line);
  if (pty.master >= 0) {
    std::snprintf(line, sizeof line, "SLCAN adapter on %s%s%s", pty.slave_path.c_str(),
                  pty.link.empty() ? "" : " linked from ", pty.link.c_str());
    say(line);
  }
  say("ready");

  // Real time: poll the bus at most one step, advance the model to now, let the drives answer.
  const MonoTime t0 = MonoClock::now();
  MonoTime last = t0, next_log = t0;
  std::array<MonoTime, 2> last_setpoint{t0, t0};
  std::array<const char*, 2> shown{drives->state(0), drives->state(1)};
  std::array<double, 2> commanded{0.0, 0.0};
  can::RxBatch batch;
  const can::Duration step = can::from_seconds(o.step_s);
  for (;;) {
    if (interrupt != nullptr && *interrupt != 0) break;
    bus.poll(step, batch);
    const MonoTime now = MonoClock::now();
    if (o.duration_s > 0 && can::seconds(now - t0) >= o.duration_s) break;
    model.advance(can::seconds(now - last));
    last = now;
    for (std::size_t k = 0; k < batch.frame_count; ++k) {
      const unsigned setpoints = drives->handle(batch.frames[k], now, bus);
      for (std::size_t i = 0; i < 2; ++i) {
        if ((setpoints & (1U << i)) != 0) last_setpoint[i] = now;
      }
    }
    const std::array<double, 2> sp{drives->setpoint_mm_s(0), drives->setpoint_mm_s(1)};
    if (sp != commanded) {
      model.command(sp[0], sp[1]);
      commanded = sp;
    }
    for (std::size_t i = 0; i < 2; ++i) {
      drives->set_measured(i, model.encoder_mm(static_cast<int>(i)),
                           model.wheel_speed_mm_s(static_cast<int>(i)));
    }
    drives->update(now, bus);
    for (std::size_t i = 0; i < 2; ++i) {
      const char* s = drives->state(i);
      if (std::strcmp(s, shown[i]) != 0) {
        const double t = can::seconds(now - t0);
        if (std::strcmp(s, "watchdog") == 0) {
          std::snprintf(line, sizeof line,
                        "t %.3f s (monotonic %.6f): %s drive (%s) watchdog: disarmed %.3f s "
                        "after its last setpoint",
                        t, mono(now), kWheelName[i], who[i].c_str(),
                        can::seconds(now - last_setpoint[i]));
        } else {
          std::snprintf(line, sizeof line, "t %.3f s (monotonic %.6f): %s drive (%s): %s", t,
                        mono(now), kWheelName[i], who[i].c_str(), s);
        }
        say(line);
        shown[i] = s;
      }
    }
    if (log.is_open() && now >= next_log) {
      const geometry::Pose& p = model.true_pose();
      std::snprintf(line, sizeof line,
                    "%.4f,%.3f,%.3f,%.6f,%.2f,%.2f,%.2f,%.2f,,,,,%s/%s,,nan,nan,\n", model.time_s(),
                    p.x_mm, p.y_mm, p.theta_rad, model.wheel_speed_mm_s(0),
                    model.wheel_speed_mm_s(1), commanded[0], commanded[1], drives->state(0),
                    drives->state(1));
      log << line;
      next_log += can::from_seconds(o.log_period_s);
      if (next_log < now) next_log = now + can::from_seconds(o.log_period_s);
    }
  }

  if (log.is_open()) {
    log.close();
    if (!log) throw Error(SourceLocation{o.log, 0, 0}, "cannot write the log");
    std::filesystem::rename(log_tmp, o.log);
  }
  const geometry::Pose& p = model.true_pose();
  std::snprintf(line, sizeof line,
                "stopped after %.2f s at (%.1f, %.1f, %.2f deg); %llu frames dropped",
                model.time_s(), p.x_mm, p.y_mm, p.theta_rad * 180.0 / std::numbers::pi,
                static_cast<unsigned long long>(lossy ? lossy->dropped() : 0));
  say(line);
  return 0;
}

}  // namespace

int nav_sim_main(int argc, const char* const* argv, std::ostream& out, std::ostream& err,
                 const volatile std::sig_atomic_t* interrupt) {
  CLI::App app{
      "nav-sim: simulated wheel drives on a CAN bus, the robot model behind them, in real time.\n"
      "The other end of nav-run --bus udp:|slcan: for tests and bench work. The drives speak the "
      "protocol of the drive configuration (--drives, the same file as nav-run's), with the "
      "host's own frame codecs:\n"
      "  odrive: ODrive CAN Simple axes: heartbeat and encoder estimates at their rates, "
      "Set_Axis_State / Set_Controller_Mode / Set_Input_Vel / Clear_Errors; the watchdog sets "
      "WATCHDOG_TIMER_EXPIRED and IDLE.\n"
      "  cia402: CANopen profile velocity: boot-up, NMT, SDO server (expedited download and "
      "upload, abort codes), controlword/statusword state machine, 0x60FF in RPDO1, statusword "
      "and 0x6064/0x606C in TPDO1/TPDO2 on their event timers, heartbeat producer; the "
      "watchdog sends EMCY 0x8250 and leaves operation enabled (--cia402-watchdog-reaction).\n"
      "  mapped: the YAML signals: setpoints decoded, velocity/position/fault/heartbeat frames "
      "encoded and sent at their period_s; the watchdog zeroes the wheel until the next "
      "setpoint.\n"
      "Runs until SIGINT/SIGTERM or --duration-s. Exit codes: 0 stopped, 2 bad input.",
      "nav-sim"};
  Options o;
  app.add_option("MAP", o.map, "bundle directory or map YAML (the robot's size and limits)")
      ->required();
  app.add_option("--bus", o.bus,
                 "udp:HOST:PORT[:LOCALPORT] (cannelloni; HOST:PORT is nav-run's end), "
                 "slcan:TTY (an existing tty), or slcan:pty (create a pseudo-terminal, print "
                 "its path)")
      ->required();
  app.add_option("--pty-link", o.pty_link,
                 "with slcan:pty: also make PATH a symlink to the pty (for nav-run --bus "
                 "slcan:PATH)");
  app.add_option("--drives", o.drives,
                 "drive configuration YAML (default: the built-in config/drives-odrive.yaml); "
                 "use the same file as nav-run");
  app.add_option("--start", o.start, "true start pose X,Y,DEG (mm, degrees) or a goal name")
      ->required();
  app.add_option("--log", o.log, "true-pose CSV, nav-run's trajectory log columns");
  app.add_option("--log-period-s", o.log_period_s, "log period (s)")->capture_default_str();
  app.add_option("--latency-s", o.latency_s, "setpoint latency of the wheels (s)");
  app.add_option("--ticks-per-mm", o.ticks_per_mm, "encoder resolution (0: exact)");
  app.add_option("--slip", o.slip, "relative wheel slip, standard deviation");
  app.add_option("--drop-rate", o.drop_rate,
                 "fraction of frames dropped in each direction (fault injection)");
  app.add_option("--seed", o.seed, "seed of the slip and the frame loss")->capture_default_str();
  app.add_option("--watchdog-s", o.watchdog_s,
                 "drive command watchdog: disarm after this long without a setpoint (0: off)")
      ->capture_default_str();
  app.add_option("--cia402-watchdog-reaction", o.cia402_reaction,
                 "CiA 402 drives' reaction to lost RPDOs (object 0x6007): quick-stop, "
                 "disable-voltage or fault")
      ->capture_default_str();
  app.add_option("--duration-s", o.duration_s, "stop after this long (0: run until a signal)");
  app.add_option("--step-s", o.step_s, "simulation and bus-poll step (s)")->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e, out, err) == 0 ? 0 : 2;
  }
  try {
    return run(o, out, interrupt);
  } catch (const Error& e) {
    if (e.where().file.empty()) err << "nav-sim: error: ";
    err << e.what() << "\n";
  } catch (const std::exception& e) {
    err << "nav-sim: error: " << e.what() << "\n";
  }
  return 2;
}

}  // namespace nav::cli
