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
#include <memory>
#include <numbers>
#include <optional>
#include <ostream>
#include <string>

#include "default_drives.hpp"
#include "nav/can/bus_health.hpp"
#include "nav/can/bus_spec.hpp"
#include "nav/can/cia402_sim.hpp"
#include "nav/can/drive_config.hpp"
#include "nav/can/lossy_bus.hpp"
#include "nav/can/sim_drive_side.hpp"
#include "nav/can/slcan.hpp"
#include "nav/can/slcan_adapter.hpp"
#include "nav/core/atomic_file.hpp"
#include "nav/core/error.hpp"
#include "nav/geometry/parse.hpp"
#include "nav/map/bundle.hpp"
#if NAV_OFFLINE_TOOLS
#include "nav/map/load.hpp"
#endif
#include "nav/run/params.hpp"
#include "nav/sensing/sensors_config.hpp"
#include "nav/sim/robot_model.hpp"
#include "nav/trajectory/log.hpp"
#include "sim_sensor_link.hpp"
#include "tool.hpp"

namespace nav::cli {
namespace {

using can::MonoClock;
using can::MonoTime;

geometry::Pose parse_start(const std::string& text, const map::Map& m) {
  if (const map::Goal* g = m.find_goal(text)) return g->pose;
  if (const auto p = geometry::try_parse_pose(text)) return *p;
  throw Error("--start '" + text + "': expected X,Y,DEG (mm, mm, degrees) or a goal of the map");
}

can::cia402::WatchdogReaction parse_reaction(const std::string& text) {
  if (text == "quick-stop") return can::cia402::WatchdogReaction::quick_stop;
  if (text == "fault") return can::cia402::WatchdogReaction::fault;
  if (text == "disable-voltage") return can::cia402::WatchdogReaction::disable_voltage;
  throw Error("--cia402-watchdog-reaction must be quick-stop, disable-voltage or fault, got '" +
              text + "'");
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

std::unique_ptr<can::SlcanAdapterBus> open_pty(Pty& pty, const std::string& link) {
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
  auto bus = std::make_unique<can::SlcanAdapterBus>(pty.master, "slcan0");  // we are the adapter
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

sim::RobotModel robot_model(const map::Robot& robot, const NavSimOptions& o,
                            const geometry::Pose& start) {
  sim::RobotModelParams mp;
  mp.wheel_base_mm = robot.wheel_base_mm;
  mp.max_wheel_speed_mm_s = robot.max_wheel_speed_mm_s;
  mp.max_wheel_accel_mm_s2 = robot.max_wheel_accel_mm_s2;
  mp.latency_s = o.latency_s;
  mp.ticks_per_mm = o.ticks_per_mm;
  mp.slip_stddev = o.slip;
  mp.seed = static_cast<std::uint64_t>(o.seed);
  return sim::RobotModel(mp, start);
}

// "node 1" or, for mapped drives, "setpoint id 0x300".
std::array<std::string, 2> drive_names(const can::DriveConfig& config,
                                       const can::SimulatedDriveSide& drives) {
  std::array<std::string, 2> who;
  for (std::size_t i = 0; i < 2; ++i) {
    char text[48];
    if (config.protocol == can::DriveProtocolKind::mapped) {
      std::snprintf(text, sizeof text, "setpoint id %#x", drives.node(i));
    } else {
      std::snprintf(text, sizeof text, "node %u", drives.node(i));
    }
    who[i] = text;
  }
  return who;
}

// The robot nav-sim plays: a bundle's map, or (with the offline tools) a map file.
map::Map read_map(const std::string& path) {
#if NAV_OFFLINE_TOOLS
  return std::filesystem::is_directory(path) ? map::read_bundle(path).map
                                             : map::load_map_file(path);
#else
  if (!std::filesystem::is_directory(path)) {
    throw Error("'" + path +
                "': this runtime-only build (NAV_OFFLINE_TOOLS=OFF) reads bundle directories "
                "only; make one with nav-map build on the laptop");
  }
  return map::read_bundle(path).map;
#endif
}

// nav-sim's end of the bus: a cannelloni UDP socket, or the USB adapter's end of an SLCAN
// link (a pty it creates, or a tty).
std::unique_ptr<can::Bus> open_link(const can::BusSpec& spec, const NavSimOptions& o, Pty& pty,
                                    const can::SlcanAdapterBus*& adapter) {
  if (spec.kind == can::BusKind::udp) return can::open_udp(spec.udp);
  if (spec.kind == can::BusKind::slcan) {
    auto a =
        spec.slcan.tty == "pty" ? open_pty(pty, o.pty_link) : can::open_slcan_adapter(spec.slcan);
    adapter = a.get();
    return a;
  }
  throw Error("nav-sim --bus '" + o.bus +
              "': expected udp:HOST:PORT[:LOCALPORT], slcan:TTY or slcan:pty");
}

std::string adapter_summary(const std::string& name, const can::SlcanAdapterCounts& c) {
  char line[400];
  std::snprintf(line, sizeof line,
                "%s: SLCAN adapter: %llu host commands, %llu refused (BELL), %llu frames "
                "transmitted, %llu not forwarded while the channel was closed, %llu while the "
                "host did not read",
                name.c_str(), static_cast<unsigned long long>(c.commands),
                static_cast<unsigned long long>(c.refused),
                static_cast<unsigned long long>(c.transmitted),
                static_cast<unsigned long long>(c.dropped_closed),
                static_cast<unsigned long long>(c.dropped_overflow));
  return line;
}

// The simulated sensors, when --params names some or --opponent gives robots to see.
std::unique_ptr<SimSensorLink> make_sensor_link(const NavSimOptions& o,
                                                const sim::GroundTruth& truth) {
  if (o.params.empty() && o.sensors.empty() && o.opponents.empty()) return nullptr;
  if (o.sensors.empty()) {
    throw Error(
        "--params and --opponent play sensors: give --sensors FILE (the same "
        "tablenav-sensors/1 file as nav-run's) to say where nav-run listens");
  }
  const sensing::SensorsConfig sensors = sensing::load_sensors_config_file(o.sensors);
  const run::RunParams params =
      o.params.empty() ? run::RunParams{} : run::load_params_file(o.params);
  std::vector<run::OpponentScript> opponents;
  for (const std::string& f : o.opponents) opponents.push_back(run::load_opponent_file(f));
  if (!opponents.empty() && !params.sim_sensors.detector_enabled) {
    throw Error("--opponent needs a detector to be seen: sim.detector in --params");
  }
  return std::make_unique<SimSensorLink>(params.sim_sensors, sensors, std::move(opponents), truth,
                                         static_cast<std::uint64_t>(o.seed));
}

int run(const NavSimOptions& o, std::ostream& out, const volatile std::sig_atomic_t* interrupt) {
  // The options first, before any file is read or the bus opened.
  const can::cia402::WatchdogReaction reaction = parse_reaction(o.cia402_reaction);
  if (!(o.drop_rate >= 0.0 && o.drop_rate < 1.0)) throw Error("--drop-rate must be in [0, 1)");
  if (!(o.step_s > 0.0 && o.step_s <= 0.01)) throw Error("--step-s must be in (0, 0.01]");
  if (!(o.log_period_s > 0.0)) throw Error("--log-period-s must be positive");
  const map::Map m = read_map(o.map);
  const geometry::Pose start = parse_start(o.start, m);
  const can::DriveConfig config =
      o.drives.empty() ? can::load_drive_config_string(kDefaultDrivesYaml, kDefaultDrivesName)
                       : can::load_drive_config_file(o.drives);

  // The bus: nav-sim is the drives' side (and, on SLCAN, the adapter's).
  const can::BusSpec spec = can::parse_bus_spec(o.bus);
  Pty pty;
  const can::SlcanAdapterBus* adapter = nullptr;
  const std::unique_ptr<can::Bus> link = open_link(spec, o, pty, adapter);
  if (!o.pty_link.empty() && pty.master < 0) throw Error("--pty-link needs --bus slcan:pty");
  std::unique_ptr<can::LossyBus> lossy;
  if (o.drop_rate > 0.0) {
    lossy = std::make_unique<can::LossyBus>(
        *link, can::LossOptions{o.drop_rate, o.drop_rate, static_cast<std::uint64_t>(o.seed)});
  }
  can::Bus& bus = lossy ? static_cast<can::Bus&>(*lossy) : *link;

  const std::unique_ptr<can::SimulatedDriveSide> drives =
      can::make_sim_drive_side(config, o.watchdog_s, reaction);

  sim::RobotModel model = robot_model(m.robot, o, start);
  const std::unique_ptr<SimSensorLink> sensors = make_sensor_link(o, model);

  std::optional<AtomicFileWriter> log;
  if (!o.log.empty()) {
    log.emplace(o.log);
  }
  std::optional<trajectory::Writer> rows;
  if (log) rows.emplace(log->stream());

  const std::array<std::string, 2> who = drive_names(config, *drives);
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
  can::BusHealth health;
  bool adapter_open = false;
  const can::Duration step = can::from_seconds(o.step_s);
  for (;;) {
    if (interrupt != nullptr && *interrupt != 0) break;
    bus.poll(step, batch);
    const MonoTime now = MonoClock::now();
    const can::BusHealth before = health;
    can::fold_bus_events(health, batch);
    for (const std::string& news : can::bus_health_news(before, health, link->name())) {
      std::snprintf(line, sizeof line, "t %.3f s: %s", can::seconds(now - t0), news.c_str());
      say(line);
    }
    if (adapter != nullptr && adapter->state().is_open() != adapter_open) {
      adapter_open = adapter->state().is_open();
      std::snprintf(line, sizeof line, "t %.3f s: SLCAN channel %s by the host",
                    can::seconds(now - t0), adapter_open ? "opened" : "closed");
      say(line);
    }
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
    if (sensors) sensors->step(model.time_s(), mono(now), bus);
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
    if (log && now >= next_log) {
      char state[64];
      std::snprintf(state, sizeof state, "%s/%s", drives->state(0), drives->state(1));
      trajectory::RowView row;
      row.t_s = model.time_s();
      row.pose = model.true_pose();
      row.v_left_mm_s = model.wheel_speed_mm_s(0);
      row.v_right_mm_s = model.wheel_speed_mm_s(1);
      row.cmd_left_mm_s = commanded[0];
      row.cmd_right_mm_s = commanded[1];
      row.status = state;
      if (sensors) {  // the opponents' true centres
        const auto opponents = sensors->opponents();
        if (!opponents.empty()) row.opponent = {opponents[0].x_mm, opponents[0].y_mm};
        if (opponents.size() > 1) row.opponent2 = {opponents[1].x_mm, opponents[1].y_mm};
      }
      rows->write(row);
      next_log += can::from_seconds(o.log_period_s);
      if (next_log < now) next_log = now + can::from_seconds(o.log_period_s);
    }
  }

  if (log) log->commit();
  const geometry::Pose& p = model.true_pose();
  std::snprintf(line, sizeof line,
                "stopped after %.2f s at (%.1f, %.1f, %.2f deg); %llu frames dropped",
                model.time_s(), p.x_mm, p.y_mm, p.theta_rad * 180.0 / std::numbers::pi,
                static_cast<unsigned long long>(lossy ? lossy->dropped() : 0));
  say(line);
  say(can::describe_bus_health(link->name(), health).c_str());
  if (adapter != nullptr) say(adapter_summary(link->name(), adapter->counts()).c_str());
  if (sensors) say(sensors->summary().c_str());
  return code(ExitCode::ok);
}

}  // namespace

int run_nav_sim(const NavSimOptions& options, std::ostream& out, std::ostream& err,
                const volatile std::sig_atomic_t* interrupt) {
  return guarded("nav-sim", err, [&] { return run(options, out, interrupt); });
}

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
      "  cia402: CANopen profile velocity: boot-up, NMT, SDO server (expedited and segmented "
      "download and upload, abort codes), heartbeat consumer (0x1016), controlword/statusword "
      "state machine, 0x60FF in RPDO1, statusword "
      "and 0x6064/0x606C in TPDO1/TPDO2 on their event timers, heartbeat producer; the "
      "watchdog sends EMCY 0x8250 and leaves operation enabled (--cia402-watchdog-reaction).\n"
      "  mapped: the YAML signals: setpoints decoded, velocity/position/fault/heartbeat frames "
      "encoded and sent at their period_s; the watchdog zeroes the wheel until the next "
      "setpoint.\n"
      "On slcan: it is the USB adapter, answering the host's commands as a Lawicel CANUSB.\n"
      "Runs until SIGINT/SIGTERM or --duration-s. Exit codes: 0 stopped, 2 bad input.",
      "nav-sim"};
  NavSimOptions o;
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
  app.add_option("--params", o.params,
                 "parameters YAML whose sim.localisation and sim.detector play the robot's "
                 "sensors (docs/sensing.md; the same file as nav-run's --params)");
  app.add_option("--sensors", o.sensors,
                 "sensors YAML tablenav-sensors/1 (nav-run's): the sensors' reports go to its "
                 "udp endpoint, else as its CAN frames on --bus");
  app.add_option("--opponent", o.opponents,
                 "scripted opponent YAML the simulated detector sees, its true place logged "
                 "(repeat for up to four)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  if (const auto rc = parse_command_line(app, argc, argv, out, err)) return *rc;
  return run_nav_sim(o, out, err, interrupt);
}

}  // namespace nav::cli
