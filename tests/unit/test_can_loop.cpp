// The CAN safety stack end to end without the controller: OdriveDrives + DriveSupervisor on one
// side, two simulated ODrive axes (with their command watchdog) on the other, over UDP on
// 127.0.0.1 and SLCAN over a pty, with frame loss, a silent drive side and a dead host.

#include <fcntl.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <new>
#include <numbers>

#include "drive_configs.hpp"
#include "free_port.hpp"
#include "nav/can/candump_log.hpp"
#include "nav/can/cannelloni.hpp"
#include "nav/can/cia402.hpp"
#include "nav/can/cia402_sim.hpp"
#include "nav/can/lossy_bus.hpp"
#include "nav/can/odrive.hpp"
#include "nav/can/odrive_sim.hpp"
#include "nav/can/slcan.hpp"
#include "nav/can/wheel_drives.hpp"
#include "nav/drive/drive_session.hpp"
#include "nav/drive/supervisor.hpp"

using namespace nav::can;
using namespace nav::drive;
using namespace std::chrono_literals;

// The per-cycle paths must not allocate.
#include "alloc_counter.hpp"

namespace {

const char* kYaml = R"(format: tablenav-drives/1
protocol: odrive
wheel: {diameter_mm: 80}
left: {node: 0, sign: -1}
right: {node: 1}
odrive: {encoder_period_s: 0.01, heartbeat_period_s: 0.05}
safety: {stale_periods: 3}
)";

constexpr Duration kCycle = 20ms;

struct Loop {
  Bus& host_bus;
  Bus& sim_bus;
  DriveConfig config;
  std::unique_ptr<BusWheelDrives> drives_owner;
  BusWheelDrives& drives;
  DriveSession session;
  std::array<odrive::SimulatedAxis, 2> axes;
  std::array<double, 2> pos_rev{0, 0};
  double cmd_mm_s = 0.0;  // what the "controller" asks for, both wheels
  SupervisorDecision decision;
  int cycles = 0;
  bool host_alive = true;
  MonoTime last_host_send{};
  RxBatch sim_batch;
  MonoTime last_physics = MonoClock::now();

  Loop(Bus& host, Bus& sim, const DriveConfig& c)
      : host_bus(host),
        sim_bus(sim),
        config(c),
        drives_owner(make_wheel_drives(host, c)),
        drives(*drives_owner),
        session(drives, supervisor_limits(c)),
        axes{odrive::SimulatedAxis({0, 0.05, 0.01, 0.1}),
             odrive::SimulatedAxis({1, 0.05, 0.01, 0.1})} {}

  void sim_step() {
    sim_bus.poll(0ms, sim_batch);
    const MonoTime now = MonoClock::now();
    for (std::size_t i = 0; i < sim_batch.frame_count; ++i) {
      for (auto& a : axes) a.handle(sim_batch.frames[i], now, sim_bus);
    }
    const double dt = seconds(now - last_physics);
    last_physics = now;
    for (std::size_t i = 0; i < 2; ++i) {
      const double v = axes[i].velocity_setpoint_rev_s();  // an ideal motor
      pos_rev[i] += v * dt;
      axes[i].set_measured(pos_rev[i], v);
      axes[i].update(now, sim_bus);
    }
  }

  void host_cycle(MonoTime now) {
    decision = session.cycle(now, cmd_mm_s, cmd_mm_s).decision;
    ++cycles;
    last_host_send = now;
  }

  // Runs both sides for `duration` or until `until` holds.
  void run(
      Duration duration, const std::function<bool()>& until = [] { return false; }) {
    const MonoTime end = MonoClock::now() + duration;
    MonoTime next_cycle = MonoClock::now();
    while (MonoClock::now() < end && !until()) {
      sim_step();
      if (host_alive) {
        drives.poll(1ms);
        const MonoTime now = MonoClock::now();
        if (now >= next_cycle) {
          host_cycle(now);
          next_cycle += kCycle;
        }
      } else {
        RxBatch sink;
        host_bus.poll(1ms, sink);  // a dead process reads nothing; keep the loop paced
      }
    }
  }

  void start() {
    run(5s, [&] {
      return decision.mode == SupervisorMode::running || decision.mode == SupervisorMode::stopped;
    });
    ASSERT_EQ(decision.mode, SupervisorMode::running) << to_string(decision.reason);
  }
};

DriveConfig config() { return load_drive_config_string(kYaml, "drives.yaml"); }

// Start, drive, shut down: every wait is on a condition with a generous bound, so a loaded
// machine only makes it slower (staleness is not under test here: the limits are relaxed so a
// descheduled test thread does not trip them; the Silent/Dead tests below cover staleness).
DriveConfig relaxed_config() {
  DriveConfig c = config();
  c.safety.stale_periods = 50;  // 0.5 s odometry, 2.5 s heartbeat
  return c;
}

void drive_and_shut_down(Loop& loop) {
  loop.start();
  loop.cmd_mm_s = 100.0;
  const double start_mm = loop.drives.feedback()[Wheel::right].position_mm;
  const MonoTime t0 = MonoClock::now();
  const auto travelled = [&] {
    return loop.drives.feedback()[Wheel::right].position_mm - start_mm;
  };
  loop.run(10s,
           [&] { return travelled() >= 40.0 || loop.decision.mode != SupervisorMode::running; });
  EXPECT_EQ(loop.decision.mode, SupervisorMode::running) << to_string(loop.decision.reason);
  EXPECT_GE(travelled(), 40.0);
  // 40 mm at 100 mm/s cannot take less than 0.4 s (less the feedback's head start of one
  // encoder period and a cycle): the host's odometry follows the motor, not the clock.
  EXPECT_GE(seconds(MonoClock::now() - t0), 0.4 - 0.05);
  // The left motor turns the other way for "forward" but reports forward travel.
  EXPECT_NEAR(loop.drives.feedback()[Wheel::left].velocity_mm_s, 100.0, 1e-3);
  EXPECT_LT(loop.pos_rev[0], 0.0);
  loop.session.request_shutdown();
  loop.run(10s, [&] { return loop.decision.mode == SupervisorMode::done; });
  ASSERT_EQ(loop.decision.mode, SupervisorMode::done);
  loop.run(5s, [&] {
    return loop.axes[0].state() == odrive::AxisState::idle &&
           loop.axes[1].state() == odrive::AxisState::idle;
  });
  for (const auto& a : loop.axes) EXPECT_EQ(a.state(), odrive::AxisState::idle);
  for (const auto& a : loop.axes) EXPECT_EQ(a.axis_error(), 0U) << "idled, not watchdogged";
}

struct UdpPair {
  std::unique_ptr<Bus> host;
  std::unique_ptr<Bus> sim;
  UdpPair() {
    UdpOptions h, s;
    h.remote_port = nav::test::free_udp_port();
    h.local_port = nav::test::free_udp_port();
    s.remote_port = h.local_port;
    s.local_port = h.remote_port;
    host = open_udp(h);
    sim = open_udp(s);
  }
};

}  // namespace

TEST(CanLoop, UdpStartDriveAndShutDown) {
  UdpPair udp;
  Loop loop(*udp.host, *udp.sim, relaxed_config());
  drive_and_shut_down(loop);
}

TEST(CanLoop, SlcanOverAPtyStartDriveAndShutDown) {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(::grantpt(master), 0);
  ASSERT_EQ(::unlockpt(master), 0);
  SlcanOptions host_options;
  host_options.tty = ::ptsname(master);
  auto host = open_slcan(host_options);
  // The simulated adapter end: SLCAN lines both ways; the host's C/S/O set-up lines are
  // "unknown replies" to it and are only counted.
  SlcanOptions sim_options;
  sim_options.configure_adapter = false;
  auto sim = make_slcan_on_fd(master, sim_options);
  Loop loop(*host, *sim, relaxed_config());
  drive_and_shut_down(loop);
}

TEST(CanLoop, TenPercentFrameLossStillRunsSafely) {
  UdpPair udp;
  LossyBus host(*udp.host, {.drop_sent = 0.1, .drop_received = 0.1, .seed = 7});
  DriveConfig c = config();
  c.safety.stale_periods = 6;  // tolerate a few lost encoder frames in a row
  Loop loop(host, *udp.sim, c);
  loop.start();
  loop.cmd_mm_s = 150.0;
  loop.run(600ms);
  EXPECT_GT(host.dropped(), 20U);
  // Either it kept running, or it stopped for a staleness reason with zero commanded; never
  // anything unsafe.
  if (loop.decision.mode != SupervisorMode::running) {
    EXPECT_EQ(loop.decision.mode, SupervisorMode::stopped);
    EXPECT_EQ(loop.decision.action, DriveAction::send_zero);
  }
  EXPECT_EQ(loop.decision.mode, SupervisorMode::running) << to_string(loop.decision.reason);
  loop.session.request_shutdown();
  loop.run(1s, [&] { return loop.decision.mode == SupervisorMode::done; });
  EXPECT_EQ(loop.decision.mode, SupervisorMode::done);
}

TEST(CanLoop, DeadHostMakesTheDrivesStopWithinTheirWatchdog) {
  UdpPair udp;
  Loop loop(*udp.host, *udp.sim, config());
  loop.start();
  loop.cmd_mm_s = 200.0;
  loop.run(100ms);
  ASSERT_GT(loop.axes[1].velocity_setpoint_rev_s(), 0.0);
  loop.host_alive = false;  // SIGKILL: nothing more is sent
  const MonoTime killed = loop.last_host_send;
  loop.run(1s, [&] {
    return loop.axes[0].velocity_setpoint_rev_s() == 0.0 &&
           loop.axes[1].velocity_setpoint_rev_s() == 0.0;
  });
  const double stopped_after_s = seconds(MonoClock::now() - killed);
  EXPECT_EQ(loop.axes[1].state(), odrive::AxisState::idle);
  EXPECT_EQ(loop.axes[1].axis_error(), odrive::kErrorWatchdogTimerExpired);
  // Watchdog 0.1 s, plus slack for a loaded test machine.
  EXPECT_LE(stopped_after_s, 0.1 + 0.05) << "watchdog 0.1 s";
}

TEST(CanLoop, SilentDrivesMakeTheHostCommandZeroWithinThreeCycles) {
  UdpPair udp;
  Loop loop(*udp.host, *udp.sim, config());
  loop.start();
  loop.cmd_mm_s = 200.0;
  loop.run(100ms);
  ASSERT_EQ(loop.decision.mode, SupervisorMode::running);
  for (auto& a : loop.axes) a.silent = true;  // nav-sim stopped
  const int at = loop.cycles;
  loop.run(1s, [&] { return loop.decision.mode == SupervisorMode::stopped; });
  ASSERT_EQ(loop.decision.mode, SupervisorMode::stopped);
  EXPECT_EQ(loop.decision.reason, StopReason::stale_odometry);
  EXPECT_LE(loop.cycles - at, 3);
  EXPECT_EQ(loop.decision.action, DriveAction::send_zero);
  loop.run(60ms);  // the zero setpoints reach the (silent but listening) drives
  for (const auto& a : loop.axes) EXPECT_EQ(a.velocity_setpoint_rev_s(), 0.0);
}

TEST(CanLoop, DriveFaultStopsTheHost) {
  UdpPair udp;
  Loop loop(*udp.host, *udp.sim, config());
  loop.start();
  loop.axes[0].raise_error(0x40);  // motor failed
  loop.run(1s, [&] { return loop.decision.mode == SupervisorMode::stopped; });
  EXPECT_EQ(loop.decision.reason, StopReason::drive_fault);
  EXPECT_EQ(loop.decision.wheel, 0);
  EXPECT_EQ(loop.drives.feedback()[Wheel::left].fault_code, 0x40U);
}

TEST(CanLoop, CyclesDoNotAllocate) {
  UdpPair udp;
  const auto log_path = std::filesystem::temp_directory_path() /
                        ("tablenav-can-alloc-" + std::to_string(::getpid()) + ".log");
  RecordingBus recorded(std::move(udp.host), log_path.string());
  LossyBus lossy(recorded, {.drop_sent = 0.05, .drop_received = 0.05, .seed = 3});
  Loop loop(lossy, *udp.sim, config());
  loop.start();  // warm-up: set-up may allocate (stdio buffers, first sends)
  loop.cmd_mm_s = 50.0;
  g_allocations = 0;
  g_counting = true;
  ::operator delete(::operator new(16));  // the counter itself works (not elidable)
  g_counting = false;
  ASSERT_EQ(g_allocations.load(), 1);
  g_allocations = 0;
  g_counting = true;
  const int before = loop.cycles;
  loop.run(200ms);
  g_counting = false;
  EXPECT_GE(loop.cycles - before, 8);
  EXPECT_EQ(g_allocations.load(), 0) << "allocations in " << loop.cycles - before << " cycles";
  std::filesystem::remove(log_path);
}

// --- CiA 402 against simulated drives --------------------------------------------------------

namespace {

struct CiaLoop {
  UdpPair udp;
  DriveConfig config = load_drive_config_string(nav::test::kCia402DrivesYaml, "cia.yaml");
  std::unique_ptr<BusWheelDrives> drives = make_wheel_drives(*udp.host, config);
  DriveSession session{*drives, supervisor_limits(config)};
  std::array<cia402::SimulatedDrive, 2> sims{cia402::SimulatedDrive({3, 0.1}),
                                             cia402::SimulatedDrive({4, 0.1})};
  std::array<double, 2> pos{0, 0};
  CycleReport report;
  double cmd_mm_s = 0.0;
  bool host_alive = true;
  MonoTime last_physics = MonoClock::now();

  void run(Duration duration, const std::function<bool()>& until) {
    const MonoTime end = MonoClock::now() + duration;
    MonoTime next_cycle = MonoClock::now();
    RxBatch batch;
    while (MonoClock::now() < end && !until()) {
      udp.sim->poll(0ms, batch);
      const MonoTime now = MonoClock::now();
      for (std::size_t i = 0; i < batch.frame_count; ++i) {
        for (auto& s : sims) s.handle(batch.frames[i], now, *udp.sim);
      }
      const double dt = seconds(now - last_physics);
      last_physics = now;
      for (std::size_t i = 0; i < 2; ++i) {
        const std::int32_t v = sims[i].velocity_setpoint();
        pos[i] += v * dt;
        sims[i].set_measured(static_cast<std::int32_t>(pos[i]), v);
        sims[i].update(now, *udp.sim);
      }
      if (!host_alive) {
        udp.host->poll(1ms, batch);
        continue;
      }
      drives->poll(1ms);
      if (MonoClock::now() >= next_cycle) {
        report = session.cycle(MonoClock::now(), cmd_mm_s, cmd_mm_s);
        next_cycle += kCycle;
      }
    }
  }
};

}  // namespace

TEST(CanLoop, Cia402OverUdpEnablesDrivesAndShutsDown) {
  CiaLoop loop;
  loop.run(3s, [&] {
    return loop.session.supervisor().mode() == SupervisorMode::running || loop.session.stopped();
  });
  ASSERT_EQ(loop.session.supervisor().mode(), SupervisorMode::running)
      << to_string(loop.report.decision.reason);
  for (const auto& s : loop.sims) {
    EXPECT_TRUE(s.operational());
    EXPECT_EQ(s.mode_of_operation(), cia402::kProfileVelocityMode);
    EXPECT_EQ(s.power_state(), cia402::PowerState::operation_enabled);
  }
  // 100π mm/s = 1 wheel rev/s = 10 motor rev/s = 600 units; the left drive is mirrored.
  loop.cmd_mm_s = 100.0 * std::numbers::pi;
  loop.run(200ms, [] { return false; });
  EXPECT_EQ(loop.session.supervisor().mode(), SupervisorMode::running);
  EXPECT_EQ(loop.sims[1].velocity_setpoint(), 600);
  EXPECT_EQ(loop.sims[0].velocity_setpoint(), -600);
  EXPECT_NEAR(loop.session.feedback()[Wheel::right].velocity_mm_s, 100.0 * std::numbers::pi, 1e-9);
  EXPECT_GT(loop.session.feedback()[Wheel::left].position_mm, 0.0);

  loop.session.request_shutdown();
  loop.run(1s, [&] { return loop.session.done(); });
  ASSERT_TRUE(loop.session.done());
  loop.run(50ms, [] { return false; });
  for (const auto& s : loop.sims) {
    EXPECT_EQ(s.power_state(), cia402::PowerState::ready_to_switch_on) << "shut down, no fault";
    EXPECT_EQ(s.velocity_setpoint(), 0);
  }
}

TEST(CanLoop, Cia402DrivesQuickStopWhenTheHostDies) {
  CiaLoop loop;
  loop.run(3s, [&] { return loop.session.supervisor().mode() == SupervisorMode::running; });
  ASSERT_EQ(loop.session.supervisor().mode(), SupervisorMode::running);
  loop.cmd_mm_s = 100.0;
  loop.run(60ms, [] { return false; });
  loop.host_alive = false;
  const MonoTime killed = MonoClock::now();
  loop.run(1s, [&] {
    return loop.sims[0].velocity_setpoint() == 0 && loop.sims[1].velocity_setpoint() == 0;
  });
  EXPECT_LE(seconds(MonoClock::now() - killed), 0.1 + 0.05);
  EXPECT_EQ(loop.sims[0].power_state(), cia402::PowerState::quick_stop_active);
  EXPECT_TRUE(loop.sims[0].watchdog_tripped());
}

// --- Record and replay -----------------------------------------------------------------------

namespace {

// Per command id, the sequence of distinct payloads (consecutive repeats merged): what was
// commanded, independent of how many cycles each phase lasted.
std::map<std::uint32_t, std::vector<std::string>> command_trace(const std::vector<LogRecord>& log,
                                                                const std::string& interface) {
  std::map<std::uint32_t, std::vector<std::string>> trace;
  for (const LogRecord& r : log) {
    const std::uint32_t cmd = odrive::command_of(r.frame.id);
    if (!interface.empty() && r.interface != interface) continue;
    if (cmd != 0x0D && cmd != 0x07 && cmd != 0x0B) continue;
    auto& seq = trace[r.frame.id];
    const std::string text = to_string(r.frame);
    if (seq.empty() || seq.back() != text) seq.push_back(text);
  }
  return trace;
}

}  // namespace

TEST(CanLoop, ReplayingARecordedLogReproducesTheCommands) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("tablenav-can-replay-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string recorded = (dir / "run.log").string();
  int running_cycles = 0;
  {
    UdpPair udp;
    RecordingBus host(std::move(udp.host), recorded);
    Loop loop(host, *udp.sim, config());
    loop.start();
    loop.cmd_mm_s = 100.0;
    const int at = loop.cycles;
    loop.run(300ms);
    running_cycles = loop.cycles - at;
    loop.session.request_shutdown();
    loop.run(1s, [&] { return loop.decision.mode == SupervisorMode::done; });
    ASSERT_EQ(loop.decision.mode, SupervisorMode::done);
    loop.run(200ms);  // feedback keeps coming: slack for the replay
    host.flush();
  }
  const std::string replayed = (dir / "replay.log").string();
  {
    LogReplayBus bus({.path = recorded, .paced = true, .sent_log_path = replayed});
    const DriveConfig c = config();
    auto drives = make_wheel_drives(bus, c);
    DriveSession session(*drives, supervisor_limits(c));
    MonoTime next = MonoClock::now();
    int running = 0;
    double cmd = 0.0;
    while (!session.done() && !bus.finished()) {
      drives->poll(1ms);
      if (MonoClock::now() < next) continue;
      next += kCycle;
      const CycleReport r = session.cycle(MonoClock::now(), cmd, cmd);
      if (r.decision.mode == SupervisorMode::running) {
        cmd = 100.0;
        if (++running > running_cycles) session.request_shutdown();
      }
      ASSERT_NE(r.decision.mode, SupervisorMode::stopped) << to_string(r.decision.reason);
    }
    EXPECT_TRUE(session.done());
    bus.flush();
  }
  // can-utils reads the recording of a real run.
  EXPECT_EQ(std::system(("log2long < " + recorded + " > /dev/null").c_str()), 0);
  const auto original = command_trace(read_candump_log(recorded), "");
  const auto replay = command_trace(read_candump_log(replayed), "");
  EXPECT_EQ(replay, original);
  ASSERT_EQ(original.count(0x02D), 1U);
  // zero → 100 mm/s (0.398 rev/s on an 80 mm wheel) → zero.
  EXPECT_EQ(original.at(0x02D).size(), 3U);
  std::filesystem::remove_all(dir);
}
