// Drive protocols behind WheelDrives (ODrive CAN Simple, CiA 402 against a scripted drive), the
// drive configuration YAML, and every DriveSupervisor transition.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <vector>

#include "nav/can/cia402.hpp"
#include "nav/can/drive_config.hpp"
#include "nav/can/loopback.hpp"
#include "nav/can/mapped.hpp"
#include "nav/can/odrive.hpp"
#include "nav/core/error.hpp"
#include "nav/drive/supervisor.hpp"

using namespace nav::can;
using namespace nav::drive;
using namespace std::chrono_literals;

namespace {

const char* kOdriveYaml = R"(format: tablenav-drives/1
protocol: odrive
wheel: {diameter_mm: 80, gear_ratio: 2}
left: {node: 0, sign: -1}
right: {node: 1}
odrive: {encoder_period_s: 0.01, heartbeat_period_s: 0.1, input_mode: vel_ramp}
safety: {stale_periods: 3, max_send_failures: 2}
)";

std::string load_error(const std::string& yaml) {
  try {
    load_drive_config_string(yaml, "drives.yaml");
  } catch (const nav::Error& e) {
    return e.what();
  }
  return "(accepted)";
}

std::vector<CanFrame> drain(Bus& bus) {
  std::vector<CanFrame> out;
  RxBatch batch;
  do {
    bus.poll(0ms, batch);
    for (std::size_t i = 0; i < batch.frame_count; ++i) out.push_back(batch.frames[i]);
  } while (batch.frame_count > 0);
  return out;
}

}  // namespace

TEST(DriveConfig, LoadsAndConvertsUnits) {
  const DriveConfig c = load_drive_config_string(kOdriveYaml, "drives.yaml");
  EXPECT_EQ(c.protocol, DriveProtocolKind::odrive);
  EXPECT_EQ(c.drives[0].node, 0);
  EXPECT_EQ(c.drives[0].sign, -1);
  EXPECT_EQ(c.drives[1].sign, 1);
  EXPECT_EQ(c.odrive.input_mode, OdriveInputMode::vel_ramp);
  // 80 mm wheel, 2:1 gearing: one motor rev is 40π mm of travel.
  const WheelScale right = c.scale(Wheel::right);
  EXPECT_NEAR(right.to_wheel_mm_s(1.0), 40.0 * std::numbers::pi, 1e-9);
  EXPECT_NEAR(right.to_motor_rev_s(40.0 * std::numbers::pi), 1.0, 1e-12);
  EXPECT_NEAR(c.scale(Wheel::left).to_motor_rev_s(40.0 * std::numbers::pi), -1.0, 1e-12);
  const SupervisorLimits l = supervisor_limits(c);
  EXPECT_NEAR(l.odometry_stale_s, 0.03, 1e-12);
  EXPECT_NEAR(l.heartbeat_stale_s, 0.3, 1e-12);
  EXPECT_EQ(l.max_send_failures, 2);
  const DriveConfig by_circumference = load_drive_config_string(
      "format: tablenav-drives/1\nprotocol: cia402\nwheel: {circumference_mm: 300}\n"
      "left: {node: 1}\nright: {node: 2, sign: -1}\ncia402: {velocity_units_per_rev_s: 4096}\n",
      "c.yaml");
  EXPECT_NEAR(by_circumference.scale(Wheel::left).mm_per_motor_rev, 300.0, 1e-9);
  EXPECT_EQ(by_circumference.cia402.velocity_units_per_rev_s, 4096.0);
}

TEST(DriveConfig, ErrorsPointAtTheNode) {
  EXPECT_EQ(load_error(""),
            "drives.yaml:1:1: error: empty drive configuration: expected format: "
            "tablenav-drives/1");
  EXPECT_EQ(load_error("format: tablenav-drives/2\n"),
            "drives.yaml:1:9: error: format must be tablenav-drives/1");
  EXPECT_EQ(
      load_error("format: tablenav-drives/1\nprotocol: canopen\n"),
      "drives.yaml:2:11: error: protocol must be one of odrive, cia402, mapped, got 'canopen'");
  EXPECT_EQ(load_error("format: tablenav-drives/1\nprotocol: odrive\nwheel: {diameter_mm: -3}\n"),
            "drives.yaml:3:22: error: wheel.diameter_mm must be positive, got -3");
  EXPECT_EQ(load_error("format: tablenav-drives/1\nprotocol: odrive\nwheel: {diameter_mm: 80}\n"
                       "left: {node: 64}\n"),
            "drives.yaml:4:14: error: left.node must be between 0 and 63, got 64");
  EXPECT_EQ(load_error("format: tablenav-drives/1\nprotocol: odrive\nwheel: {diameter_mm: 80}\n"
                       "left: {node: 1, sign: 0}\n"),
            "drives.yaml:4:23: error: left.sign must be 1 or -1, got 0");
  EXPECT_EQ(load_error("format: tablenav-drives/1\nprotocol: odrive\nwheel: {diameter_mm: 80}\n"
                       "left: {node: 1}\nright: {node: 1}\n"),
            "drives.yaml:5:8: error: left and right drives share node id 1");
  EXPECT_EQ(load_error("format: tablenav-drives/1\nprotocol: odrive\nwheel: {diameter_mm: 80}\n"
                       "left: {node: 1}\nright: {node: 2}\nodrive: {rate: 3}\n"),
            "drives.yaml:6:10: error: unknown key 'rate' in odrive: expected one of "
            "encoder_period_s, heartbeat_period_s, input_mode, enable_retry_s");
  EXPECT_EQ(load_error("format: tablenav-drives/1\nprotocol: odrive\nwheel: {diameter_mm: 80}\n"
                       "right: {node: 2}\n"),
            "drives.yaml:1:1: error: missing key 'left': expected {node, sign}");
  EXPECT_EQ(load_error("format: tablenav-drives/1\nformat: x\n").substr(0, 14), "drives.yaml:2:");
  EXPECT_EQ(load_error("format: [\n").substr(0, 12), "drives.yaml:");
  EXPECT_THROW(load_drive_config_file("/nonexistent/drives.yaml"), nav::Error);
}

// OdriveDrives against frames scripted on the other end of a loopback bus.
TEST(OdriveDrives, SetpointsEnableFeedbackAndIdle) {
  auto [host_bus, drive_bus] = make_loopback_pair();
  const DriveConfig config = load_drive_config_string(kOdriveYaml, "drives.yaml");
  odrive::OdriveDrives drives(*host_bus, config);
  const double mm_per_rev = 40.0 * std::numbers::pi;

  // Setpoints: left is mirrored (sign -1).
  ASSERT_EQ(drives.send_velocity(2.5 * mm_per_rev, 2.5 * mm_per_rev), SendStatus::ok);
  auto frames = drain(*drive_bus);
  ASSERT_EQ(frames.size(), 2U);
  EXPECT_EQ(to_string(frames[0]), "00D#000020C000000000");
  EXPECT_EQ(to_string(frames[1]), "02D#0000204000000000");
  // Non-finite setpoints never reach the wire.
  drives.send_velocity(std::nan(""), std::numeric_limits<double>::infinity());
  frames = drain(*drive_bus);
  EXPECT_EQ(to_string(frames[0]), "00D#0000000000000000");

  // Enable: controller mode then closed loop, per axis; in progress until heartbeats say so.
  const MonoTime t0 = MonoClock::now();
  EXPECT_EQ(drives.enable(t0), EnableStatus::in_progress);
  frames = drain(*drive_bus);
  ASSERT_EQ(frames.size(), 4U);
  EXPECT_EQ(to_string(frames[0]), "00B#0200000002000000");
  EXPECT_EQ(to_string(frames[1]), "007#08000000");
  EXPECT_EQ(to_string(frames[3]), "027#08000000");
  EXPECT_EQ(drives.enable(t0 + 10ms), EnableStatus::in_progress);
  EXPECT_TRUE(drain(*drive_bus).empty()) << "no repeat before the retry interval";
  EXPECT_EQ(drives.enable(t0 + 250ms), EnableStatus::in_progress);
  EXPECT_EQ(drain(*drive_bus).size(), 4U) << "a lost request is repeated";

  odrive::Heartbeat hb;
  hb.axis_state = odrive::AxisState::closed_loop_control;
  drive_bus->try_send(odrive::heartbeat_frame(0, hb));
  drive_bus->try_send(odrive::heartbeat_frame(1, hb));
  drive_bus->try_send(odrive::encoder_estimates_frame(1, {1.5f, -2.0f}));
  drive_bus->try_send(odrive::encoder_estimates_frame(0, {1.5f, -2.0f}));
  drive_bus->try_send(odrive::encoder_estimates_frame(7, {9.0f, 9.0f}));  // another node
  drives.poll(100ms);
  EXPECT_EQ(drives.enable(t0 + 300ms), EnableStatus::enabled);
  const DrivesFeedback& fb = drives.feedback();
  EXPECT_TRUE(fb[Wheel::left].has_heartbeat);
  EXPECT_EQ(fb[Wheel::right].status, AxisStatus::enabled);
  EXPECT_NEAR(fb[Wheel::right].position_mm, 1.5 * mm_per_rev, 1e-4);
  EXPECT_NEAR(fb[Wheel::right].velocity_mm_s, -2.0 * mm_per_rev, 1e-4);
  EXPECT_NEAR(fb[Wheel::left].position_mm, -1.5 * mm_per_rev, 1e-4);
  EXPECT_GE(fb[Wheel::left].odometry_time, t0);

  // The drive's own watchdog disarms it: idle, not a fault. Then an axis error: a fault.
  hb.axis_state = odrive::AxisState::idle;
  drive_bus->try_send(odrive::heartbeat_frame(1, hb));
  drives.poll(100ms);
  EXPECT_EQ(drives.feedback()[Wheel::right].status, AxisStatus::idle);
  hb.axis_error = 0x800;
  drive_bus->try_send(odrive::heartbeat_frame(0, hb));
  drives.poll(100ms);
  EXPECT_TRUE(drives.feedback()[Wheel::left].fault);
  EXPECT_EQ(drives.feedback()[Wheel::left].fault_code, 0x800U);
  EXPECT_EQ(drives.enable(t0 + 1s), EnableStatus::failed);

  drain(*drive_bus);
  EXPECT_EQ(drives.idle(), SendStatus::ok);
  frames = drain(*drive_bus);
  ASSERT_EQ(frames.size(), 2U);
  EXPECT_EQ(to_string(frames[0]), "007#01000000");
  EXPECT_EQ(to_string(frames[1]), "027#01000000");
  EXPECT_EQ(drives.clear_errors(), SendStatus::ok);
  EXPECT_EQ(to_string(drain(*drive_bus)[0]), "018#00");
}

TEST(OdriveDrives, BusEventsReachTheFeedback) {
  auto [host_bus, drive_bus] = make_loopback_pair({.capacity = 2});
  const DriveConfig config = load_drive_config_string(kOdriveYaml, "drives.yaml");
  odrive::OdriveDrives drives(*host_bus, config);
  EXPECT_EQ(drives.send_velocity(0, 0), SendStatus::ok);
  EXPECT_EQ(drives.send_velocity(0, 0), SendStatus::would_block);  // ring full
  EXPECT_THROW(odrive::OdriveDrives(*host_bus,
                                    [] {
                                      DriveConfig c;
                                      c.wheel.diameter_mm = 80;
                                      c.drives = {WheelDriveConfig{2, 1}, WheelDriveConfig{2, 1}};
                                      return c;
                                    }()),
               nav::Error);
}

namespace {

// A scripted CiA 402 drive: an object dictionary written by SDO, NMT state, the power state
// machine driven by the RPDO1 controlword, TPDOs on request.
class FakeCia402Drive {
 public:
  explicit FakeCia402Drive(int node) : node_(node) {}

  std::map<std::pair<int, int>, std::uint32_t> od;
  std::uint32_t obj(int index, int sub) { return od[{index, sub}]; }
  std::vector<std::uint16_t> controlwords;
  std::int32_t target_velocity = 0;
  std::uint16_t statusword = 0x0250;  // switch on disabled
  bool operational = false;
  std::uint32_t abort_index = 0;           // reply with an abort when this object is written
  bool mute = false;                       // ignore SDO requests (timeout test)
  std::uint32_t device_type = 0x00020192;  // 0x1000: CiA 402

  void handle(const CanFrame& f, Bus& bus) {
    const auto n = static_cast<std::uint32_t>(node_);
    if (f.id == 0 && f.dlc == 2 && (f.data[1] == node_ || f.data[1] == 0)) {
      operational = f.data[0] == 0x01;
    } else if (f.id == 0x600 + n && !mute) {
      const int index = f.data[1] | (f.data[2] << 8);
      CanFrame r = make_frame(0x580 + n, {0x60, f.data[1], f.data[2], f.data[3], 0, 0, 0, 0});
      if (static_cast<std::uint32_t>(index) == abort_index) {
        r = make_frame(0x580 + n, {0x80, f.data[1], f.data[2], f.data[3], 0x00, 0x00, 0x02, 0x06});
      } else if ((f.data[0] & 0xE0) == 0x40) {
        // An upload (the identity reads): 4 bytes, expedited; 0x1000 says CiA 402.
        const std::uint32_t v = index == 0x1000 ? device_type : obj(index, f.data[3]);
        r = make_frame(0x580 + n,
                       {0x43, f.data[1], f.data[2], f.data[3], static_cast<std::uint8_t>(v),
                        static_cast<std::uint8_t>(v >> 8), static_cast<std::uint8_t>(v >> 16),
                        static_cast<std::uint8_t>(v >> 24)});
      } else {
        const int unused = (f.data[0] >> 2) & 3;
        std::uint32_t v = 0;
        for (int i = 0; i < 4 - unused; ++i) v |= std::uint32_t{f.data[4 + i]} << (8 * i);
        od[{index, f.data[3]}] = v;
      }
      bus.try_send(r);
    } else if (f.id == 0x200 + n && operational && f.dlc == 6) {
      const auto cw = static_cast<std::uint16_t>(f.data[0] | (f.data[1] << 8));
      target_velocity = static_cast<std::int32_t>(
          std::uint32_t{f.data[2]} | (std::uint32_t{f.data[3]} << 8) |
          (std::uint32_t{f.data[4]} << 16) | (std::uint32_t{f.data[5]} << 24));
      if (controlwords.empty() || controlwords.back() != cw) controlwords.push_back(cw);
      apply(cw);
    }
  }

  void apply(std::uint16_t cw) {
    using cia402::PowerState;
    const PowerState s = cia402::decode_statusword(statusword);
    if ((cw & 0x80) != 0 && s == PowerState::fault)
      statusword = 0x0250;
    else if ((cw & 0x87) == 0x06)
      statusword = 0x0231;  // shutdown → ready to switch on
    else if ((cw & 0x8F) == 0x07 && s == PowerState::ready_to_switch_on)
      statusword = 0x0233;
    else if ((cw & 0x8F) == 0x0F &&
             (s == PowerState::switched_on || s == PowerState::operation_enabled))
      statusword = 0x0237;
    else if ((cw & 0x82) == 0x00)
      statusword = 0x0250;  // disable voltage
  }

  void publish(Bus& bus, std::int32_t position, std::int32_t velocity) const {
    const auto n = static_cast<std::uint32_t>(node_);
    bus.try_send(cia402::heartbeat(
        node_, operational ? cia402::NmtState::operational : cia402::NmtState::pre_operational));
    if (!operational) return;
    bus.try_send(make_frame(0x180 + n, {static_cast<std::uint8_t>(statusword),
                                        static_cast<std::uint8_t>(statusword >> 8)}));
    const auto p = static_cast<std::uint32_t>(position);
    const auto v = static_cast<std::uint32_t>(velocity);
    bus.try_send(make_frame(
        0x280 + n, {static_cast<std::uint8_t>(p), static_cast<std::uint8_t>(p >> 8),
                    static_cast<std::uint8_t>(p >> 16), static_cast<std::uint8_t>(p >> 24),
                    static_cast<std::uint8_t>(v), static_cast<std::uint8_t>(v >> 8),
                    static_cast<std::uint8_t>(v >> 16), static_cast<std::uint8_t>(v >> 24)}));
  }

 private:
  int node_;
};

const char* kCiaYaml = R"(format: tablenav-drives/1
protocol: cia402
wheel: {diameter_mm: 100, gear_ratio: 10}
left: {node: 3, sign: -1}
right: {node: 4}
cia402: {velocity_units_per_rev_s: 60, position_units_per_rev: 4096, pdo_period_s: 0.01,
         heartbeat_period_s: 0.05, sdo_timeout_s: 0.02, sdo_retries: 2}
)";

struct CiaRig {
  std::pair<std::unique_ptr<Bus>, std::unique_ptr<Bus>> buses = make_loopback_pair();
  DriveConfig config = load_drive_config_string(kCiaYaml, "cia.yaml");
  cia402::Cia402Drives drives{*buses.first, config};
  FakeCia402Drive left{3}, right{4};
  MonoTime now = MonoClock::now();

  // One control cycle: zero setpoints, an enable step, the drives answer, the host reads.
  EnableStatus cycle(std::int32_t position = 0, std::int32_t velocity = 0) {
    drives.send_velocity(0, 0);
    const EnableStatus s = drives.enable(now);
    for (const CanFrame& f : drain(*buses.second)) {
      left.handle(f, *buses.second);
      right.handle(f, *buses.second);
    }
    left.publish(*buses.second, position, velocity);
    right.publish(*buses.second, position, velocity);
    drives.poll(0ms);
    now += 10ms;
    return s;
  }
};

}  // namespace

TEST(Cia402Drives, ConfiguresPdosAndWalksThePowerStateMachine) {
  CiaRig rig;
  EnableStatus s = EnableStatus::in_progress;
  int cycles = 0;
  while (s == EnableStatus::in_progress && cycles < 100) {
    s = rig.cycle();
    ++cycles;
  }
  ASSERT_EQ(s, EnableStatus::enabled) << "after " << cycles << " cycles";
  for (FakeCia402Drive* d : {&rig.left, &rig.right}) {
    EXPECT_TRUE(d->operational);
    EXPECT_EQ(d->obj(0x6060, 0), 3U) << "profile velocity mode";
    EXPECT_EQ(d->obj(0x1017, 0), 50U) << "heartbeat producer ms";
    EXPECT_EQ(d->obj(0x1016, 1), (127U << 16) | 100U) << "consumer of the host's heartbeat";
    EXPECT_EQ(d->obj(0x6007, 0), 3U) << "quick stop when the host is lost";
    EXPECT_EQ(d->obj(0x1600, 0), 2U);
    EXPECT_EQ(d->obj(0x1600, 1), 0x60400010U);
    EXPECT_EQ(d->obj(0x1600, 2), 0x60FF0020U);
    EXPECT_EQ(d->obj(0x1A00, 1), 0x60410010U);
    EXPECT_EQ(d->obj(0x1A01, 1), 0x60640020U);
    EXPECT_EQ(d->obj(0x1A01, 2), 0x606C0020U);
    EXPECT_EQ(d->obj(0x1800, 5), 10U) << "TPDO event timer ms";
    // Shutdown → switch on → enable operation, never skipping a step.
    ASSERT_GE(d->controlwords.size(), 3U);
    const std::vector<std::uint16_t> tail(d->controlwords.end() - 3, d->controlwords.end());
    EXPECT_EQ(tail, (std::vector<std::uint16_t>{0x0006, 0x0007, 0x000F}));
    EXPECT_EQ(d->target_velocity, 0) << "zero while enabling";
  }
  EXPECT_EQ(rig.left.obj(0x1400, 1), 0x203U) << "RPDO1 COB-ID re-enabled";
  EXPECT_EQ(rig.right.obj(0x1801, 1), 0x284U);
  EXPECT_EQ(rig.drives.power_state(Wheel::left), cia402::PowerState::operation_enabled);

  // Setpoints in drive units: 100π mm/s is one wheel rev/s = 10 motor rev/s = 600 units.
  rig.drives.send_velocity(100.0 * std::numbers::pi, 100.0 * std::numbers::pi);
  for (const CanFrame& f : drain(*rig.buses.second)) {
    rig.left.handle(f, *rig.buses.second);
    rig.right.handle(f, *rig.buses.second);
  }
  EXPECT_EQ(rig.right.target_velocity, 600);
  EXPECT_EQ(rig.left.target_velocity, -600);

  // Feedback: 40960 position units = 10 motor revs = one wheel rev = 100π mm.
  rig.cycle(40960, 600);
  const DrivesFeedback& fb = rig.drives.feedback();
  EXPECT_NEAR(fb[Wheel::right].position_mm, 100.0 * std::numbers::pi, 1e-9);
  EXPECT_NEAR(fb[Wheel::right].velocity_mm_s, 100.0 * std::numbers::pi, 1e-9);
  EXPECT_NEAR(fb[Wheel::left].position_mm, -100.0 * std::numbers::pi, 1e-9);
  EXPECT_TRUE(fb[Wheel::left].has_heartbeat);
  EXPECT_EQ(fb[Wheel::left].status, AxisStatus::enabled);

  // A fault in the statusword, then an EMCY.
  rig.right.statusword = 0x0218;
  rig.cycle();
  EXPECT_TRUE(rig.drives.feedback()[Wheel::right].fault);
  rig.buses.second->try_send(make_frame(0x083, {0x10, 0x23, 0x01, 0, 0, 0, 0, 0}));
  rig.drives.poll(0ms);
  EXPECT_TRUE(rig.drives.feedback()[Wheel::left].fault);
  EXPECT_EQ(rig.drives.feedback()[Wheel::left].fault_code, 0x2310U);

  // Idle: shutdown with zero velocity.
  drain(*rig.buses.second);
  rig.drives.idle();
  const auto frames = drain(*rig.buses.second);
  ASSERT_EQ(frames.size(), 2U);
  EXPECT_EQ(to_string(frames[0]), "203#060000000000");
}

// Issue #19, 6: the identity is read before enabling; a device that is not a CiA 402 drive
// is not enabled; the host's heartbeat goes out every cycle for the drives' consumers.
TEST(Cia402Drives, ReadsTheIdentityFirstAndRefusesAnotherDeviceProfile) {
  CiaRig rig;
  rig.right.od[{0x1018, 1}] = 0x4E415653;
  rig.right.od[{0x1018, 4}] = 77;
  EnableStatus s = EnableStatus::in_progress;
  for (int i = 0; i < 100 && s == EnableStatus::in_progress; ++i) s = rig.cycle();
  ASSERT_EQ(s, EnableStatus::enabled);
  EXPECT_EQ(rig.drives.identity(Wheel::right).device_type, 0x00020192U);
  EXPECT_EQ(rig.drives.identity(Wheel::right).vendor_id, 0x4E415653U);
  EXPECT_EQ(rig.drives.identity(Wheel::right).serial, 77U);
  rig.drives.send_velocity(0, 0);
  int heartbeats = 0;
  for (const CanFrame& f : drain(*rig.buses.second)) {
    if (f.id == 0x77F) {
      ++heartbeats;
      EXPECT_EQ(to_string(f), "77F#05") << "operational";
    }
  }
  EXPECT_EQ(heartbeats, 1) << "one a cycle";
  EXPECT_TRUE(rig.drives.is_host_frame(make_frame(0x77F, {5})));

  CiaRig other;
  other.left.device_type = 0x00000191;  // CiA 401 I/O module
  s = EnableStatus::in_progress;
  for (int i = 0; i < 100 && s == EnableStatus::in_progress; ++i) s = other.cycle();
  EXPECT_EQ(s, EnableStatus::failed);
  EXPECT_EQ(other.drives.abort_code(Wheel::left), cia402::kNotCia402Device);
  EXPECT_EQ(other.left.obj(0x6060, 0), 0U) << "nothing written to it";
}

TEST(Cia402Drives, SdoAbortFailsEnable) {
  CiaRig rig;
  rig.right.abort_index = 0x6060;  // drive without profile velocity mode
  EnableStatus s = EnableStatus::in_progress;
  for (int i = 0; i < 50 && s == EnableStatus::in_progress; ++i) s = rig.cycle();
  EXPECT_EQ(s, EnableStatus::failed);
  EXPECT_EQ(rig.drives.abort_code(Wheel::right), 0x06020000U);
  EXPECT_EQ(rig.drives.abort_code(Wheel::left), 0U);
}

TEST(Cia402Drives, SilentDriveFailsAfterRetries) {
  CiaRig rig;
  rig.left.mute = true;
  EnableStatus s = EnableStatus::in_progress;
  int cycles = 0;
  int sdo_requests = 0;
  while (s == EnableStatus::in_progress && cycles < 100) {
    rig.drives.send_velocity(0, 0);
    s = rig.drives.enable(rig.now);
    for (const CanFrame& f : drain(*rig.buses.second)) sdo_requests += f.id == 0x603 ? 1 : 0;
    rig.now += 10ms;
    ++cycles;
  }
  EXPECT_EQ(s, EnableStatus::failed);
  EXPECT_EQ(sdo_requests, 3) << "first attempt and two retries";
}

// --- DriveSupervisor -------------------------------------------------------------------------

namespace {

struct SupervisorRig {
  SupervisorLimits limits;
  DrivesFeedback fb;
  MonoTime now = MonoTime{} + 100s;
  SendStatus last_send = SendStatus::ok;
  EnableStatus enable = EnableStatus::in_progress;

  SupervisorRig() {
    limits.odometry_stale_s = 0.03;
    limits.heartbeat_stale_s = 0.3;
    limits.max_send_failures = 3;
    limits.startup_zero_cycles = 2;
    limits.shutdown_zero_cycles = 2;
    limits.enable_timeout_s = 1.0;
  }
  void fresh() {
    for (WheelFeedback& w : fb.wheels) {
      w.has_heartbeat = w.has_odometry = true;
      w.heartbeat_time = w.odometry_time = now;
      if (!w.fault) w.status = AxisStatus::enabled;
    }
  }
  SupervisorDecision step(DriveSupervisor& s) {
    const SupervisorDecision d = s.step({now, &fb, last_send, enable});
    now += 10ms;
    return d;
  }
  // Drives the supervisor to running.
  void start(DriveSupervisor& s) {
    step(s);
    step(s);
    enable = EnableStatus::enabled;
    fresh();
    const SupervisorDecision d = step(s);
    ASSERT_EQ(d.mode, SupervisorMode::running);
  }
};

}  // namespace

TEST(DriveSupervisor, SendsZeroBeforeEnablingThenRuns) {
  SupervisorRig rig;
  DriveSupervisor s(rig.limits);
  SupervisorDecision d = rig.step(s);
  EXPECT_EQ(d.mode, SupervisorMode::starting);
  EXPECT_EQ(d.action, DriveAction::send_zero);
  EXPECT_FALSE(d.integrate_pose);
  d = rig.step(s);
  EXPECT_EQ(d.mode, SupervisorMode::enabling);
  EXPECT_EQ(d.action, DriveAction::send_zero) << "second start-up zero";
  d = rig.step(s);
  EXPECT_EQ(d.action, DriveAction::send_zero_and_enable);
  rig.enable = EnableStatus::enabled;  // enabled, but no odometry yet: keep enabling
  d = rig.step(s);
  EXPECT_EQ(d.action, DriveAction::send_zero_and_enable);
  rig.fresh();
  d = rig.step(s);
  EXPECT_EQ(d.mode, SupervisorMode::running);
  EXPECT_EQ(d.action, DriveAction::send_setpoints);
  EXPECT_TRUE(d.integrate_pose);
  EXPECT_EQ(d.reason, StopReason::none);
}

TEST(DriveSupervisor, EnableFailureAndTimeoutStop) {
  {
    SupervisorRig rig;
    DriveSupervisor s(rig.limits);
    rig.step(s);
    rig.step(s);
    rig.enable = EnableStatus::failed;
    const SupervisorDecision d = rig.step(s);
    EXPECT_EQ(d.mode, SupervisorMode::stopped);
    EXPECT_EQ(d.reason, StopReason::enable_failed);
  }
  SupervisorRig rig;
  DriveSupervisor s(rig.limits);
  SupervisorDecision d;
  for (int i = 0; i < 200 && d.mode != SupervisorMode::stopped; ++i) d = rig.step(s);
  EXPECT_EQ(d.reason, StopReason::enable_timeout);
  EXPECT_EQ(d.action, DriveAction::send_zero);
}

TEST(DriveSupervisor, StaleOdometryStopsAndLatches) {
  SupervisorRig rig;
  DriveSupervisor s(rig.limits);
  rig.start(s);
  rig.fresh();
  rig.fb.wheels[1].odometry_time = rig.now - 31ms;
  SupervisorDecision d = rig.step(s);
  EXPECT_EQ(d.mode, SupervisorMode::stopped);
  EXPECT_EQ(d.reason, StopReason::stale_odometry);
  EXPECT_EQ(d.wheel, 1);
  EXPECT_EQ(d.action, DriveAction::send_zero);
  EXPECT_FALSE(d.integrate_pose);
  rig.fresh();  // feedback recovers: the stop stays
  d = rig.step(s);
  EXPECT_EQ(d.mode, SupervisorMode::stopped);
  EXPECT_EQ(d.action, DriveAction::send_zero);
  EXPECT_EQ(d.reason, StopReason::stale_odometry);
}

TEST(DriveSupervisor, ImplausibleOdometryStops) {
  // Top speed 800 mm/s: in 10 ms between stamps a wheel may move 1.5 x 800 x (0.01 + 0.1) + 10
  // = 142 mm; a speed beyond 1200 mm/s or a non-finite value is implausible too.
  const auto run = [](auto&& spoil) {
    SupervisorRig rig;
    rig.limits.max_wheel_speed_mm_s = 800.0;
    DriveSupervisor s(rig.limits);
    rig.start(s);
    for (int i = 0; i < 5; ++i) {  // plausible travel: 8 mm per 10 ms on both wheels
      rig.fresh();
      for (WheelFeedback& w : rig.fb.wheels) {
        w.position_mm += 8.0;
        w.velocity_mm_s = 800.0;
      }
      EXPECT_EQ(rig.step(s).mode, SupervisorMode::running);
    }
    rig.fresh();
    spoil(rig.fb.wheels[1]);
    return rig.step(s);
  };
  SupervisorDecision d = run([](WheelFeedback& w) { w.position_mm += 141.0; });
  EXPECT_EQ(d.mode, SupervisorMode::running) << "a jump within the allowance";
  d = run([](WheelFeedback& w) { w.position_mm -= 1500.0; });  // a rebooted drive counts from 0
  EXPECT_EQ(d.mode, SupervisorMode::stopped);
  EXPECT_EQ(d.reason, StopReason::implausible_odometry);
  EXPECT_EQ(d.wheel, 1);
  EXPECT_FALSE(d.integrate_pose);
  EXPECT_EQ(d.action, DriveAction::send_zero);
  d = run([](WheelFeedback& w) { w.velocity_mm_s = 1300.0; });
  EXPECT_EQ(d.reason, StopReason::implausible_odometry);
  d = run([](WheelFeedback& w) { w.position_mm = std::numeric_limits<double>::quiet_NaN(); });
  EXPECT_EQ(d.reason, StopReason::implausible_odometry);
  // Without a top speed there is no check.
  SupervisorRig rig;
  DriveSupervisor s(rig.limits);
  rig.start(s);
  rig.fresh();
  rig.fb.wheels[0].position_mm += 5000.0;
  EXPECT_EQ(rig.step(s).mode, SupervisorMode::running);
}

TEST(DriveSupervisor, EachFailureHasItsReason) {
  struct Case {
    const char* name;
    void (*spoil)(SupervisorRig&);
    StopReason reason;
    int wheel;
  };
  const Case cases[] = {
      {"stale heartbeat", [](SupervisorRig& r) { r.fb.wheels[0].heartbeat_time = r.now - 301ms; },
       StopReason::stale_heartbeat, 0},
      {"never heard", [](SupervisorRig& r) { r.fb.wheels[1].has_odometry = false; },
       StopReason::stale_odometry, 1},
      {"fault", [](SupervisorRig& r) { r.fb.wheels[1].fault = true; }, StopReason::drive_fault, 1},
      {"disarmed", [](SupervisorRig& r) { r.fb.wheels[0].status = AxisStatus::idle; },
       StopReason::drive_disarmed, 0},
      {"bus off", [](SupervisorRig& r) { r.fb.bus.bus_off = true; }, StopReason::bus_off, -1},
      {"device lost", [](SupervisorRig& r) { r.fb.bus.device_lost = true; },
       StopReason::device_lost, -1},
  };
  for (const Case& c : cases) {
    SupervisorRig rig;
    DriveSupervisor s(rig.limits);
    rig.start(s);
    rig.fresh();
    c.spoil(rig);
    const SupervisorDecision d = rig.step(s);
    EXPECT_EQ(d.mode, SupervisorMode::stopped) << c.name;
    EXPECT_EQ(d.reason, c.reason) << c.name << ": " << to_string(d.reason);
    EXPECT_EQ(d.wheel, c.wheel) << c.name;
    EXPECT_EQ(d.action, DriveAction::send_zero) << c.name;
  }
}

TEST(DriveSupervisor, RepeatedSendFailuresStopButOneDoesNot) {
  SupervisorRig rig;
  DriveSupervisor s(rig.limits);
  rig.start(s);
  rig.last_send = SendStatus::would_block;
  rig.fresh();
  EXPECT_EQ(rig.step(s).mode, SupervisorMode::running);
  rig.last_send = SendStatus::ok;
  rig.fresh();
  EXPECT_EQ(rig.step(s).mode, SupervisorMode::running);
  EXPECT_EQ(s.consecutive_send_failures(), 0);
  rig.last_send = SendStatus::would_block;
  SupervisorDecision d;
  for (int i = 0; i < 3; ++i) {
    rig.fresh();
    d = rig.step(s);
  }
  EXPECT_EQ(d.mode, SupervisorMode::stopped);
  EXPECT_EQ(d.reason, StopReason::send_failures);
}

TEST(DriveSupervisor, FaultDuringStartupStops) {
  SupervisorRig rig;
  DriveSupervisor s(rig.limits);
  rig.fb.wheels[0].fault = true;
  const SupervisorDecision d = rig.step(s);
  EXPECT_EQ(d.mode, SupervisorMode::stopped);
  EXPECT_EQ(d.reason, StopReason::drive_fault);
}

TEST(DriveSupervisor, ShutdownSendsZeroTwiceThenIdles) {
  for (bool from_stop : {false, true}) {
    SupervisorRig rig;
    DriveSupervisor s(rig.limits);
    rig.start(s);
    if (from_stop) {
      rig.fb.bus.bus_off = true;
      ASSERT_EQ(rig.step(s).mode, SupervisorMode::stopped);
    }
    s.request_shutdown();
    rig.fresh();
    SupervisorDecision d = rig.step(s);
    EXPECT_EQ(d.mode, SupervisorMode::shutting_down);
    EXPECT_EQ(d.action, DriveAction::send_zero);
    EXPECT_FALSE(d.integrate_pose);
    EXPECT_EQ(d.reason, from_stop ? StopReason::bus_off : StopReason::shutdown)
        << "the first reason is kept";
    EXPECT_EQ(rig.step(s).action, DriveAction::send_zero);
    d = rig.step(s);
    EXPECT_EQ(d.action, DriveAction::idle);
    EXPECT_EQ(d.mode, SupervisorMode::done);
    EXPECT_EQ(rig.step(s).action, DriveAction::nothing);
  }
}

TEST(DriveSupervisor, ShutdownDuringStartupStillZeroesFirst) {
  SupervisorRig rig;
  DriveSupervisor s(rig.limits);
  s.request_shutdown();
  EXPECT_EQ(rig.step(s).action, DriveAction::send_zero);
  EXPECT_EQ(rig.step(s).action, DriveAction::send_zero);
  EXPECT_EQ(rig.step(s).action, DriveAction::idle);
}

// --- YAML-described (mapped) drives ----------------------------------------------------------

namespace {

const char* kMappedYaml = R"(format: tablenav-drives/1
protocol: mapped
left: {sign: -1}
mapped:
  left:
    setpoint: {id: 0x300, dlc: 4, offset_bits: 0, bits: 16, type: signed, scale: 0.5}
    velocity: {id: 0x310, offset_bits: 0, bits: 16, type: signed, scale: 0.5, period_s: 0.01}
    position: {id: 0x310, offset_bits: 16, bits: 32, type: signed, endian: big, scale: 0.1}
    fault: {id: 0x310, offset_bits: 48, bits: 8, type: unsigned}
  right:
    setpoint: {id: 0x300, dlc: 4, offset_bits: 16, bits: 16, type: signed, scale: 0.5}
    velocity: {id: 0x311, offset_bits: 0, bits: 32, type: float32, period_s: 0.02,
               stale_after_s: 0.05}
    heartbeat: {id: 0x18FF0001, period_s: 0.1}
)";

}  // namespace

TEST(MappedSignals, ExtractAndEncodeBitFields) {
  SignalSpec s;
  s.present = true;
  s.id = 0x123;
  s.offset_bits = 4;
  s.bits = 12;
  s.type = SignalType::signed_int;
  s.scale = 2.0;
  CanFrame f = make_frame(0x123, {0x0F, 0, 0, 0, 0, 0, 0, 0xFF});
  mapped::encode(f, s, -10.0);  // raw -5 = 0xFFB in 12 bits
  EXPECT_EQ(to_string(f), "123#BFFF0000000000FF") << "low nibble and other bytes kept";
  double v = 0;
  ASSERT_TRUE(mapped::decode(f, s, v));
  EXPECT_EQ(v, -10.0);
  mapped::encode(f, s, 1e9);  // saturates at 2047
  ASSERT_TRUE(mapped::extract(f, s, v));
  EXPECT_EQ(v, 2047.0);
  s.type = SignalType::unsigned_int;
  mapped::encode(f, s, -4.0);  // unsigned saturates at 0
  ASSERT_TRUE(mapped::extract(f, s, v));
  EXPECT_EQ(v, 0.0);

  SignalSpec be;
  be.id = 0x123;
  be.offset_bits = 16;
  be.bits = 32;
  be.big_endian = true;
  be.type = SignalType::signed_int;
  CanFrame g = make_frame(0x123, {0, 0, 0, 0, 0, 0, 0, 0});
  mapped::encode(g, be, -2.0);
  EXPECT_EQ(to_string(g), "123#0000FFFFFFFE0000");
  SignalSpec fl = be;
  fl.type = SignalType::float32;
  fl.big_endian = false;
  fl.offset_bits = 0;
  mapped::encode(g, fl, 2.5);
  EXPECT_EQ(to_string(g), "123#00002040FFFE0000");
  ASSERT_TRUE(mapped::decode(g, fl, v));
  EXPECT_EQ(v, 2.5);
  EXPECT_FALSE(mapped::decode(make_frame(0x124, {0, 0, 0, 0}), fl, v)) << "other id";
  EXPECT_FALSE(mapped::decode(make_frame(0x123, {0, 0}), fl, v)) << "too short";

  std::mt19937 rng(3);
  for (int i = 0; i < 2000; ++i) {
    SignalSpec r;
    r.id = 0x10;
    r.type = static_cast<SignalType>(rng() % 2);
    r.bits = 1 + static_cast<int>(rng() % 32);
    r.offset_bits = static_cast<int>(rng() % static_cast<unsigned>(65 - r.bits));
    const double lo = r.type == SignalType::signed_int ? -std::ldexp(1.0, r.bits - 1) : 0.0;
    const double span = std::ldexp(1.0, r.bits) - 1.0;
    const double raw = std::floor(lo + span * std::uniform_real_distribution<double>(0, 1)(rng));
    CanFrame h = make_frame(0x10, {1, 2, 3, 4, 5, 6, 7, 8});
    mapped::encode(h, r, raw);
    ASSERT_TRUE(mapped::extract(h, r, v));
    ASSERT_EQ(v, raw) << r.bits << " bits at " << r.offset_bits;
  }
}

TEST(MappedDrives, SharedSetpointFrameFeedbackAndLimits) {
  const DriveConfig c = load_drive_config_string(kMappedYaml, "mapped.yaml");
  EXPECT_EQ(c.protocol, DriveProtocolKind::mapped);
  EXPECT_TRUE(c.mapped.wheels[1].heartbeat.extended);
  const SupervisorLimits l = supervisor_limits(c);
  EXPECT_NEAR(l.odometry_stale_s, 0.05, 1e-12) << "max(3 × 0.01, explicit 0.05)";
  EXPECT_NEAR(l.heartbeat_stale_s, 0.3, 1e-12) << "right heartbeat 3 × 0.1";

  auto [host, drive] = make_loopback_pair();
  mapped::MappedDrives drives(*host, c);
  ASSERT_EQ(drives.send_velocity(100.0, 100.0), SendStatus::ok);
  auto frames = drain(*drive);
  ASSERT_EQ(frames.size(), 1U) << "both setpoints in one frame";
  // left mirrored: -100 / 0.5 = -200 = 0xFF38; right 200 = 0x00C8.
  EXPECT_EQ(to_string(frames[0]), "300#38FFC800");
  EXPECT_EQ(drives.enable(MonoClock::now()), EnableStatus::in_progress);

  drive->try_send(make_frame(0x310, {0x38, 0xFF, 0x00, 0x00, 0x03, 0xE8, 0x00, 0x00}));
  CanFrame right_vel = make_frame(0x311, {0, 0, 0, 0});
  SignalSpec fl = c.mapped.wheels[1].velocity;
  mapped::encode(right_vel, fl, 123.5);
  drive->try_send(right_vel);
  drive->try_send(make_frame(0x18FF0001, {}, true));
  drives.poll(50ms);
  const DrivesFeedback& fb = drives.feedback();
  EXPECT_EQ(fb[Wheel::left].velocity_mm_s, 100.0);
  EXPECT_NEAR(fb[Wheel::left].position_mm, -100.0, 1e-9);  // 1000 × 0.1, mirrored
  EXPECT_TRUE(fb[Wheel::left].has_heartbeat) << "feedback frames are the heartbeat";
  EXPECT_EQ(fb[Wheel::right].velocity_mm_s, 123.5);
  EXPECT_TRUE(fb[Wheel::right].has_heartbeat);
  EXPECT_EQ(drives.enable(MonoClock::now()), EnableStatus::enabled);
  EXPECT_EQ(fb[Wheel::right].status, AxisStatus::enabled);

  drive->try_send(make_frame(0x310, {0, 0, 0, 0, 0, 0, 0x07, 0}));
  drives.poll(50ms);
  EXPECT_TRUE(drives.feedback()[Wheel::left].fault);
  EXPECT_EQ(drives.feedback()[Wheel::left].fault_code, 7U);
  EXPECT_EQ(drives.enable(MonoClock::now()), EnableStatus::failed);
  drain(*drive);
  drives.idle();
  EXPECT_EQ(to_string(drain(*drive)[0]), "300#00000000");
}

TEST(MappedDrives, ConfigErrors) {
  const std::string head = "format: tablenav-drives/1\nprotocol: mapped\nmapped:\n  left:\n";
  const std::string right =
      "  right:\n    setpoint: {id: 0x301}\n    velocity: {id: 0x311, period_s: 0.01}\n";
  EXPECT_EQ(load_error(head + "    setpoint: {id: 0x300}\n    velocity: {id: 0x310}\n" + right),
            "drives.yaml:6:15: error: mapped.left.velocity needs period_s (how often the drive "
            "sends it)");
  EXPECT_EQ(load_error(head + "    setpoint: {id: 0x300, dlc: 2, offset_bits: 8}\n" + right),
            "drives.yaml:5:15: error: mapped.left.setpoint: bits 8..23 do not fit in dlc 2");
  EXPECT_EQ(load_error(head + "    setpoint: {id: 0x300, endian: big, bits: 12}\n" + right),
            "drives.yaml:5:15: error: mapped.left.setpoint: big-endian and float32 signals must "
            "be byte-aligned (offset_bits and bits multiples of 8)");
  EXPECT_EQ(load_error(head + "    setpoint: {id: 0x300}\n" + right),
            "drives.yaml:5:5: error: mapped.left is missing signal 'velocity'");
  EXPECT_EQ(load_error(head + "    setpoint: {id: 0x20000000}\n" + right),
            "drives.yaml:5:20: error: mapped.left.setpoint.id must be a CAN id 0..0x1FFFFFFF, "
            "got '0x20000000'");
  EXPECT_EQ(load_error(head +
                       "    setpoint: {id: 0x301, bits: 8}\n    velocity: {id: 0x310, "
                       "period_s: 0.01}\n" +
                       right),
            "drives.yaml:8:5: error: mapped: the left and right setpoints overlap in frame 769");
  EXPECT_EQ(load_error("format: tablenav-drives/1\nprotocol: odrive\nwheel: {diameter_mm: 1}\n"
                       "left: {node: 1}\nright: {node: 2}\nmapped: {}\n"),
            "drives.yaml:6:1: error: a 'mapped' section needs protocol: mapped");
}

// A stepped replay finds the recorded cycles by the host's own frames: every frame a protocol
// sends must count as the host's, and none of the drives' frames may.
TEST(WheelDrives, EachProtocolTellsItsOwnFrames) {
  const MonoTime now = MonoClock::now();
  const auto exercise = [&](BusWheelDrives& drives, Bus& drive_end) {
    drives.send_velocity(120.0, -80.0);
    for (int i = 0; i < 40; ++i) drives.enable(now + std::chrono::milliseconds(25 * i));
    drives.idle();
    drives.clear_errors();
    const std::vector<CanFrame> sent = drain(drive_end);
    EXPECT_GE(sent.size(), 2U);  // mapped: the setpoint frame, then zero
    for (const CanFrame& f : sent) EXPECT_TRUE(drives.is_host_frame(f)) << to_string(f);
  };
  {
    auto [host, drive] = make_loopback_pair();
    odrive::OdriveDrives drives(*host, load_drive_config_string(kOdriveYaml, "drives.yaml"));
    exercise(drives, *drive);
    EXPECT_TRUE(drives.is_host_frame(odrive::request_encoder_estimates(1)));
    EXPECT_FALSE(drives.is_host_frame(odrive::heartbeat_frame(0, {})));
    EXPECT_FALSE(drives.is_host_frame(odrive::encoder_estimates_frame(1, {})));
    EXPECT_FALSE(drives.is_host_frame(odrive::set_input_vel(2, 1.0f))) << "another node";
  }
  {
    auto [host, drive] = make_loopback_pair();
    cia402::Cia402Drives drives(*host, load_drive_config_string(kCiaYaml, "cia.yaml"));
    exercise(drives, *drive);
    EXPECT_TRUE(drives.is_host_frame(cia402::nmt(cia402::NmtCommand::start, 3)));
    EXPECT_FALSE(drives.is_host_frame(cia402::heartbeat(3, cia402::NmtState::operational)));
    for (const std::uint32_t base :
         {cia402::kTpdo1Base, cia402::kTpdo2Base, cia402::kSdoResponseBase, cia402::kEmcyBase}) {
      EXPECT_FALSE(drives.is_host_frame(make_frame(base + 4, {0, 0, 0, 0, 0, 0, 0, 0})));
    }
    EXPECT_FALSE(drives.is_host_frame(cia402::rpdo1(5, 0x000F, 0))) << "another node";
  }
  {
    auto [host, drive] = make_loopback_pair();
    mapped::MappedDrives drives(*host, load_drive_config_string(kMappedYaml, "mapped.yaml"));
    exercise(drives, *drive);
    EXPECT_FALSE(drives.is_host_frame(make_frame(0x310, {0, 0, 0, 0, 0, 0, 0, 0})));
    EXPECT_FALSE(drives.is_host_frame(make_frame(0x311, {0, 0, 0, 0})));
    EXPECT_FALSE(drives.is_host_frame(make_frame(0x18FF0001, {}, true)));
  }
}
