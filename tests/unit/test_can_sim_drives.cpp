// The drive side of the protocols (the simulated drives nav-sim runs) against the host side
// (the WheelDrives nav-run runs), in one process over an in-process bus, on a simulated clock:
// CiA 402 boot-up, NMT, SDO server (uploads, downloads, abort codes), the power state machine,
// TPDO and heartbeat periods, the RPDO watchdog and its reactions, a node reset; mapped drives'
// setpoints, feedback frames at their periods, watchdog and fault. The frames both ends exchange
// are checked byte for byte against the CANopen layouts in test_can_codecs.cpp.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "drive_configs.hpp"
#include "nav/can/cia402.hpp"
#include "nav/can/cia402_sim.hpp"
#include "nav/can/loopback.hpp"
#include "nav/can/mapped.hpp"
#include "nav/can/wheel_drives.hpp"
#include "nav/drive/drive_session.hpp"

using namespace nav::can;
using namespace nav::drive;
using namespace std::chrono_literals;

namespace {

// Forwards to a bus and keeps what was sent (the drives' transmissions).
class TapBus final : public Bus {
 public:
  explicit TapBus(Bus& inner) : inner_(inner) {}
  SendStatus try_send(const CanFrame& f) noexcept override {
    sent.push_back(f);
    sent.back().time = now;
    return inner_.try_send(f);
  }
  void poll(Duration timeout, RxBatch& out) noexcept override { inner_.poll(timeout, out); }
  int fd() const noexcept override { return inner_.fd(); }
  const std::string& name() const noexcept override { return inner_.name(); }

  std::vector<CanFrame> sent;
  MonoTime now{};
  // Frames sent with this id in [from, to).
  int count(std::uint32_t id, MonoTime from, MonoTime to) const {
    int n = 0;
    for (const CanFrame& f : sent) n += f.id == id && f.time >= from && f.time < to ? 1 : 0;
    return n;
  }

 private:
  Bus& inner_;
};

// Host drives and two simulated drives on a simulated clock: 1 ms steps, a host cycle every
// 20 ms (zero + enable until enabled, then the commanded speed), an ideal motor.
struct CiaRig {
  std::pair<std::unique_ptr<Bus>, std::unique_ptr<Bus>> buses = make_loopback_pair();
  TapBus drive_bus{*buses.second};
  DriveConfig config;
  cia402::Cia402Drives host{*buses.first, config};
  std::array<cia402::SimulatedDrive, 2> drives;
  std::array<double, 2> pos{0, 0};
  MonoTime now = MonoTime{} + 1000s;
  MonoTime next_cycle = now;
  bool host_alive = true;
  bool enabled = false;
  double cmd_mm_s = 0.0;
  EnableStatus enable = EnableStatus::in_progress;

  // The host writes 0x6007 (cia402.on_host_loss) at enable: the reaction under test.
  static DriveConfig config_for(cia402::WatchdogReaction reaction) {
    DriveConfig c = load_drive_config_string(nav::test::kCia402DrivesYaml, "cia.yaml");
    c.cia402.on_host_loss = static_cast<int>(reaction);
    return c;
  }
  explicit CiaRig(cia402::WatchdogReaction reaction = cia402::WatchdogReaction::quick_stop)
      : config(config_for(reaction)),
        drives{cia402::SimulatedDrive({3, 0.1, reaction}),
               cia402::SimulatedDrive({4, 0.1, reaction})} {}

  void step() {
    drive_bus.now = now;
    RxBatch batch;
    buses.second->poll(0ms, batch);
    for (std::size_t k = 0; k < batch.frame_count; ++k) {
      for (auto& d : drives) d.handle(batch.frames[k], now, drive_bus);
    }
    for (std::size_t i = 0; i < 2; ++i) {
      const std::int32_t v = drives[i].velocity_setpoint();
      pos[i] +=
          v / config.cia402.velocity_units_per_rev_s * config.cia402.position_units_per_rev * 0.001;
      drives[i].set_measured(static_cast<std::int32_t>(std::lround(pos[i])), v);
      drives[i].update(now, drive_bus);
    }
    host.poll(0ms);
    if (host_alive && now >= next_cycle) {
      if (enabled) {
        host.send_velocity(cmd_mm_s, cmd_mm_s);
      } else {
        host.send_velocity(0, 0);
        enable = host.enable(now);
        enabled = enable == EnableStatus::enabled;
      }
      next_cycle += 20ms;
    }
    now += 1ms;
  }
  void run(
      Duration d, const std::function<bool()>& until = [] { return false; }) {
    const MonoTime end = now + d;
    while (now < end && !until()) step();
  }
  // Requests a read of node's object over SDO and returns the decoded reply.
  cia402::SdoReply sdo(const CanFrame& request, int node) {
    buses.first->try_send(request);
    const std::size_t before = drive_bus.sent.size();
    step();
    cia402::SdoReply r;
    r.kind = cia402::SdoReplyKind::other;
    for (std::size_t k = before; k < drive_bus.sent.size(); ++k) {
      if (cia402::decode_sdo_reply(drive_bus.sent[k], node, r)) return r;
    }
    r.abort_code = 0xDEAD;  // no reply at all
    return r;
  }
};

}  // namespace

TEST(Cia402Device, BootsEnablesFollowsAndReportsAtItsPeriods) {
  CiaRig rig;
  rig.host_alive = false;
  rig.run(200ms);
  // Boot-up (0x700+n, state 0) and pre-operational: nothing else until configured.
  ASSERT_FALSE(rig.drive_bus.sent.empty());
  EXPECT_EQ(to_string(rig.drive_bus.sent[0]), "703#00");
  EXPECT_EQ(to_string(rig.drive_bus.sent[1]), "704#00");
  EXPECT_EQ(rig.drive_bus.sent.size(), 2U) << "no heartbeat before 0x1017, no PDO before start";
  EXPECT_EQ(rig.drives[0].nmt_state(), cia402::NmtState::pre_operational);

  rig.host_alive = true;
  const MonoTime t0 = rig.now;
  rig.run(2s, [&] { return rig.enabled || rig.enable == EnableStatus::failed; });
  ASSERT_TRUE(rig.enabled) << to_string(rig.enable);
  std::printf("enabled after %.3f s (simulated)\n", seconds(rig.now - t0));
  EXPECT_LT(seconds(rig.now - t0), 0.5) << "set-up at the pace of SDO round trips";
  for (const auto& d : rig.drives) {
    EXPECT_TRUE(d.operational());
    EXPECT_EQ(d.mode_of_operation(), cia402::kProfileVelocityMode);
    EXPECT_EQ(d.power_state(), cia402::PowerState::operation_enabled);
  }
  // The identity, read first; the device name through a segmented upload.
  EXPECT_STREQ(rig.host.identity(Wheel::right).name.data(), "nav-sim CiA 402 drive");
  EXPECT_EQ(rig.host.identity(Wheel::right).vendor_id, cia402::kVendorId);
  EXPECT_EQ(rig.host.identity(Wheel::right).serial, 0x1004U);
  for (const CanFrame& f : rig.drive_bus.sent) {
    EXPECT_NE(f.data[0], 0x80) << "no SDO abort during set-up: " << to_string(f);
  }
  // Setpoints in drive units: 100π mm/s = one wheel rev/s = 10 motor rev/s = 600 rpm.
  rig.cmd_mm_s = 100.0 * std::numbers::pi;
  rig.run(100ms);
  EXPECT_EQ(rig.drives[1].velocity_setpoint(), 600);
  EXPECT_EQ(rig.drives[0].velocity_setpoint(), -600) << "mirrored";
  // The host sees the motor through TPDO2: 10 rev/s for 1 s = one wheel revolution.
  const double start_mm = rig.host.feedback()[Wheel::right].position_mm;
  const MonoTime from = rig.now;
  rig.run(1s);
  const WheelFeedback& right = rig.host.feedback()[Wheel::right];
  EXPECT_NEAR(right.velocity_mm_s, 100.0 * std::numbers::pi, 1e-9);
  EXPECT_NEAR(right.position_mm - start_mm, 100.0 * std::numbers::pi, 2.0);
  EXPECT_NEAR(rig.host.feedback()[Wheel::left].velocity_mm_s, 100.0 * std::numbers::pi, 1e-9);
  EXPECT_EQ(right.status, AxisStatus::enabled);
  // Periods: TPDOs every 10 ms (the event timer written by the host), heartbeat every 50 ms.
  EXPECT_NEAR(rig.drive_bus.count(0x284, from, rig.now), 100, 1);
  EXPECT_NEAR(rig.drive_bus.count(0x184, from, rig.now), 100, 1);
  EXPECT_NEAR(rig.drive_bus.count(0x704, from, rig.now), 20, 1);
  // Idle: shutdown → ready to switch on, velocity 0, no watchdog.
  rig.host.idle();
  rig.host_alive = false;
  rig.run(20ms);
  for (const auto& d : rig.drives) {
    EXPECT_EQ(d.power_state(), cia402::PowerState::ready_to_switch_on);
    EXPECT_EQ(d.velocity_setpoint(), 0);
  }
  rig.run(300ms);
  for (const auto& d : rig.drives) EXPECT_FALSE(d.watchdog_tripped()) << "not enabled: no watchdog";
}

TEST(Cia402Device, SdoServerUploadsDownloadsAndAborts) {
  CiaRig rig;
  rig.host_alive = false;
  rig.run(5ms);
  using cia402::SdoReplyKind;
  namespace ac = cia402::abort_code;
  const auto upload = [&](std::uint16_t index, std::uint8_t sub) {
    return rig.sdo(cia402::sdo_upload(4, index, sub), 4);
  };
  const auto download = [&](std::uint16_t index, std::uint8_t sub, std::uint32_t v, int size) {
    return rig.sdo(cia402::sdo_download(4, index, sub, v, size), 4);
  };
  cia402::SdoReply r = upload(0x1000, 0);
  ASSERT_EQ(r.kind, SdoReplyKind::upload_ok);
  EXPECT_EQ(r.value, cia402::kDeviceType);
  EXPECT_EQ(r.size, 4);
  r = upload(0x6041, 0);
  ASSERT_EQ(r.kind, SdoReplyKind::upload_ok);
  EXPECT_EQ(cia402::decode_statusword(static_cast<std::uint16_t>(r.value)),
            cia402::PowerState::switch_on_disabled);
  EXPECT_EQ(r.size, 2);
  // Written values read back.
  EXPECT_EQ(download(0x1017, 0, 250, 2).kind, SdoReplyKind::download_ok);
  r = upload(0x1017, 0);
  EXPECT_EQ(r.value, 250U);
  EXPECT_EQ(download(0x6007, 0, 2, 2).kind, SdoReplyKind::download_ok);
  EXPECT_EQ(upload(0x6007, 0).value, 2U);
  // Abort codes.
  const auto aborted = [](const cia402::SdoReply& reply) {
    return reply.kind == SdoReplyKind::abort ? reply.abort_code : 0;
  };
  EXPECT_EQ(aborted(upload(0x2345, 0)), ac::no_object);
  EXPECT_EQ(aborted(download(0x2345, 0, 1, 1)), ac::no_object);
  EXPECT_EQ(aborted(upload(0x1017, 1)), ac::no_sub_index);
  EXPECT_EQ(aborted(upload(0x1800, 3)), ac::no_sub_index);
  EXPECT_EQ(aborted(download(0x6041, 0, 0x27, 2)), ac::read_only);
  EXPECT_EQ(aborted(download(0x1017, 0, 100, 4)), ac::length_mismatch);
  EXPECT_EQ(aborted(download(0x6060, 0, 1, 1)), ac::value_range) << "profile position";
  EXPECT_EQ(aborted(download(0x1400, 1, 0x80000305, 4)), ac::value_range) << "another COB-ID";
  // Mapping: only while the PDO is disabled and its count is 0, and only the one layout.
  EXPECT_EQ(aborted(download(0x1600, 1, 0x60400010, 4)), 0U);
  EXPECT_EQ(aborted(download(0x1600, 2, 0x607A0020, 4)), 0U);
  EXPECT_EQ(aborted(download(0x1600, 0, 2, 1)), ac::cannot_map) << "target position";
  EXPECT_EQ(aborted(download(0x1600, 2, 0x60FF0020, 4)), 0U);
  EXPECT_EQ(aborted(download(0x1600, 0, 2, 1)), 0U);
  EXPECT_EQ(aborted(download(0x1600, 1, 0x60400010, 4)), ac::device_state) << "count not 0";
  EXPECT_EQ(aborted(download(0x1400, 1, 0x204, 4)), 0U);
  EXPECT_EQ(aborted(download(0x1600, 0, 0, 1)), ac::device_state) << "PDO valid";
  // A segmented download of a numeric object (issue #19, 6): initiate, one last segment.
  r = rig.sdo(cia402::sdo_download_segmented(4, 0x1017, 0, 2), 4);
  EXPECT_EQ(r.kind, SdoReplyKind::download_ok);
  const std::uint8_t ms[2] = {0x2C, 0x01};  // 300
  r = rig.sdo(cia402::sdo_download_segment(4, false, ms, 2, true), 4);
  EXPECT_EQ(r.kind, SdoReplyKind::download_segment_ok);
  EXPECT_EQ(upload(0x1017, 0).value, 300U);
  // A toggle bit that does not alternate aborts.
  EXPECT_EQ(rig.sdo(cia402::sdo_download_segmented(4, 0x2000, 0, 8), 4).kind,
            SdoReplyKind::download_ok);
  const std::uint8_t text[7] = {'a', 'b', 'c', 'd', 'e', 'f', 'g'};
  EXPECT_EQ(rig.sdo(cia402::sdo_download_segment(4, false, text, 7, false), 4).kind,
            SdoReplyKind::download_segment_ok);
  EXPECT_EQ(aborted(rig.sdo(cia402::sdo_download_segment(4, false, text, 1, true), 4)),
            ac::toggle_bit);
  // The device name comes in segments.
  r = upload(0x1008, 0);
  ASSERT_EQ(r.kind, SdoReplyKind::upload_segmented);
  EXPECT_EQ(r.value, 21U);
  std::string name;
  bool toggle = false;
  for (int i = 0; i < 5; ++i) {
    r = rig.sdo(cia402::sdo_upload_segment_request(4, toggle), 4);
    ASSERT_EQ(r.kind, SdoReplyKind::upload_segment);
    EXPECT_EQ(r.toggle, toggle);
    name.append(reinterpret_cast<const char*>(r.segment.data()), r.segment_length);
    toggle = !toggle;
    if (r.last) break;
  }
  EXPECT_EQ(name, "nav-sim CiA 402 drive");
  CanFrame bad = cia402::sdo_upload(4, 0x1000, 0);
  bad.data[0] = 0xE0;
  EXPECT_EQ(aborted(rig.sdo(bad, 4)), ac::bad_command);
  // Stopped: no SDO service at all; a node reset boots up again with the defaults.
  rig.buses.first->try_send(cia402::nmt(cia402::NmtCommand::stop, 4));
  rig.step();
  EXPECT_EQ(upload(0x1000, 0).abort_code, 0xDEADU) << "no reply when stopped";
  rig.buses.first->try_send(cia402::nmt(cia402::NmtCommand::reset_node, 0));  // all nodes
  const std::size_t before = rig.drive_bus.sent.size();
  rig.step();
  ASSERT_GE(rig.drive_bus.sent.size(), before + 2);
  EXPECT_EQ(to_string(rig.drive_bus.sent[before]), "703#00");
  EXPECT_EQ(upload(0x1017, 0).value, 0U) << "defaults after the reset";
}

class Cia402Watchdog : public ::testing::TestWithParam<cia402::WatchdogReaction> {};

TEST_P(Cia402Watchdog, LeavesOperationEnabledWhenRpdosStopAndTheHostRecovers) {
  CiaRig rig(GetParam());
  rig.run(2s, [&] { return rig.enabled; });
  ASSERT_TRUE(rig.enabled);
  rig.cmd_mm_s = 200.0;
  rig.run(200ms);
  ASSERT_NE(rig.drives[0].velocity_setpoint(), 0);
  // The host stops sending: the drives disarm 100 ms after their last RPDO (1 ms steps).
  rig.host_alive = false;
  rig.run(1s, [&] { return rig.drives[0].watchdog_tripped() && rig.drives[1].watchdog_tripped(); });
  ASSERT_TRUE(rig.drives[0].watchdog_tripped());
  // rig.now is one step past the update that tripped.
  const double after = seconds(rig.now - rig.drives[0].last_rpdo());
  EXPECT_GT(after, 0.1);
  EXPECT_LE(after, 0.103);
  using cia402::PowerState;
  const PowerState expected = GetParam() == cia402::WatchdogReaction::fault ? PowerState::fault
                              : GetParam() == cia402::WatchdogReaction::quick_stop
                                  ? PowerState::quick_stop_active
                                  : PowerState::switch_on_disabled;
  for (const auto& d : rig.drives) {
    EXPECT_EQ(d.power_state(), expected);
    EXPECT_EQ(d.velocity_setpoint(), 0);
  }
  // The host heard why: EMCY 0x8250 (RPDO timeout) and the new statusword.
  rig.run(20ms);
  for (const WheelFeedback& w : rig.host.feedback().wheels) {
    EXPECT_TRUE(w.fault);
    EXPECT_EQ(w.fault_code, cia402::kEmcyRpdoTimeout);
    EXPECT_NE(w.status, AxisStatus::enabled);
  }
  EXPECT_EQ(rig.host.power_state(Wheel::left), expected);
  // An operator clears the errors; idle, then enable again walks the state machine back up.
  rig.host_alive = true;
  rig.host.clear_errors();
  rig.host.idle();
  rig.enabled = false;
  rig.cmd_mm_s = 0.0;
  rig.run(3s, [&] { return rig.enabled || rig.enable == EnableStatus::failed; });
  ASSERT_TRUE(rig.enabled) << to_string(rig.enable);
  for (const auto& d : rig.drives) {
    EXPECT_EQ(d.power_state(), PowerState::operation_enabled);
    EXPECT_FALSE(d.watchdog_tripped());
  }
}

INSTANTIATE_TEST_SUITE_P(Reactions, Cia402Watchdog,
                         ::testing::Values(cia402::WatchdogReaction::quick_stop,
                                           cia402::WatchdogReaction::disable_voltage,
                                           cia402::WatchdogReaction::fault),
                         [](const auto& param_info) {
                           switch (param_info.param) {
                             case cia402::WatchdogReaction::quick_stop:
                               return std::string("QuickStop");
                             case cia402::WatchdogReaction::disable_voltage:
                               return std::string("DisableVoltage");
                             default:
                               return std::string("Fault");
                           }
                         });

TEST(Cia402Device, NodeResetMakesTheHostConfigureItAgain) {
  CiaRig rig;
  rig.run(2s, [&] { return rig.enabled; });
  ASSERT_TRUE(rig.enabled);
  // A drive resets (brown-out): boot-up, its PDO set-up gone.
  rig.buses.first->try_send(cia402::nmt(cia402::NmtCommand::reset_node, 3));
  rig.run(30ms);
  EXPECT_EQ(rig.drives[0].nmt_state(), cia402::NmtState::pre_operational);
  EXPECT_NE(rig.host.feedback()[Wheel::left].status, AxisStatus::enabled);
  rig.enabled = false;
  rig.run(2s, [&] { return rig.enabled || rig.enable == EnableStatus::failed; });
  ASSERT_TRUE(rig.enabled) << to_string(rig.enable);
  EXPECT_EQ(rig.drives[0].power_state(), cia402::PowerState::operation_enabled);
  EXPECT_TRUE(rig.drives[0].operational());
  // NMT stop while enabled loses the RPDOs: the watchdog's reaction at once.
  rig.buses.first->try_send(cia402::nmt(cia402::NmtCommand::stop, 4));
  rig.run(2ms);
  EXPECT_EQ(rig.drives[1].power_state(), cia402::PowerState::quick_stop_active);
  EXPECT_TRUE(rig.drives[1].watchdog_tripped());
}

// --- mapped ----------------------------------------------------------------------------------

namespace {

// Both setpoints in one frame, the left feedback in one frame (big-endian position, a fault
// byte), the right in float32 at another period, a heartbeat of its own on an extended id.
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
    velocity: {id: 0x311, offset_bits: 0, bits: 32, type: float32, period_s: 0.02}
    position: {id: 0x312, offset_bits: 0, bits: 32, type: float32}
    heartbeat: {id: 0x18FF0001, period_s: 0.1}
)";

}  // namespace

TEST(MappedDevice, SetpointsFeedbackPeriodsWatchdogAndFault) {
  auto ends = make_loopback_pair();  // not a structured binding: lambdas capture these
  std::unique_ptr<Bus>& host_end = ends.first;
  std::unique_ptr<Bus>& drive_end = ends.second;
  TapBus bus(*drive_end);
  const DriveConfig config = load_drive_config_string(kMappedYaml, "mapped.yaml");
  mapped::MappedDrives host(*host_end, config);
  mapped::SimulatedDrives drives(config, 0.1);
  MonoTime now = MonoTime{} + 1000s;
  std::array<double, 2> speed{0, 0}, travel{0, 0};
  const auto step = [&] {
    bus.now = now;
    RxBatch batch;
    drive_end->poll(0ms, batch);
    for (std::size_t k = 0; k < batch.frame_count; ++k) drives.handle(batch.frames[k], now);
    for (std::size_t i = 0; i < 2; ++i) {
      speed[i] = drives.setpoint_mm_s(static_cast<Wheel>(i));
      travel[i] += speed[i] * 0.001;
      drives.set_measured(static_cast<Wheel>(i), travel[i], speed[i]);
    }
    drives.update(now, bus);
    host.poll(0ms);
    now += 1ms;
  };
  EXPECT_EQ(host.enable(now), EnableStatus::in_progress) << "no feedback yet";
  step();
  EXPECT_EQ(host.enable(now), EnableStatus::enabled) << "the first feedback frames";
  EXPECT_EQ(drives.setpoint_mm_s(Wheel::left), 0.0) << "nothing commanded yet";

  // Setpoints decoded with the host's layout (0.5 mm/s steps), signs undone.
  ASSERT_EQ(host.send_velocity(123.4, -56.7), SendStatus::ok);
  step();
  EXPECT_NEAR(drives.setpoint_mm_s(Wheel::left), 123.4, 0.25);
  EXPECT_NEAR(drives.setpoint_mm_s(Wheel::right), -56.7, 0.25);
  EXPECT_TRUE(drives.commanded(Wheel::left));
  // Feedback at the signals' periods: 0x310 every 10 ms, 0x311 every 20 ms, 0x312 (no period
  // of its own) with the right velocity, the heartbeat every 100 ms.
  const MonoTime from = now;
  for (int i = 0; i < 1000; ++i) {
    if (i % 20 == 0) host.send_velocity(123.4, -56.7);
    step();
  }
  EXPECT_NEAR(bus.count(0x310, from, now), 100, 1);
  EXPECT_NEAR(bus.count(0x311, from, now), 50, 1);
  EXPECT_NEAR(bus.count(0x312, from, now), 50, 1);
  EXPECT_NEAR(bus.count(0x18FF0001, from, now), 10, 1);
  // The host reads back what the drive measured, within a quantum (and, for the travel, what
  // the wheel moved since the last frame: one period).
  const DrivesFeedback& fb = host.feedback();
  EXPECT_NEAR(fb[Wheel::left].velocity_mm_s, speed[0], 0.25);
  EXPECT_NEAR(fb[Wheel::left].position_mm, travel[0], 0.1 + std::abs(speed[0]) * 0.01);
  EXPECT_NEAR(fb[Wheel::right].velocity_mm_s, speed[1], 1e-4);
  EXPECT_NEAR(fb[Wheel::right].position_mm, travel[1], 1e-3 + std::abs(speed[1]) * 0.02);
  EXPECT_GT(fb[Wheel::left].position_mm, 100.0);
  EXPECT_LT(fb[Wheel::right].position_mm, -50.0);
  EXPECT_EQ(fb[Wheel::left].status, AxisStatus::enabled);

  // Watchdog: no setpoint for 100 ms → zero, until the next one.
  MonoTime last = drives.last_setpoint(Wheel::left);
  while (drives.commanded(Wheel::left) && now - last < 1s) step();
  EXPECT_GT(seconds(now - last), 0.1);
  EXPECT_LE(seconds(now - last), 0.102);
  EXPECT_TRUE(drives.watchdog_tripped(Wheel::right));
  EXPECT_EQ(drives.setpoint_mm_s(Wheel::right), 0.0);
  host.send_velocity(10.0, 10.0);
  step();
  EXPECT_FALSE(drives.watchdog_tripped(Wheel::left));
  EXPECT_NEAR(drives.setpoint_mm_s(Wheel::left), 10.0, 0.25);

  // A fault code in the left frame reaches the host; the enable fails.
  drives.set_fault(Wheel::left, 7);
  for (int i = 0; i < 20; ++i) step();
  EXPECT_TRUE(host.feedback()[Wheel::left].fault);
  EXPECT_EQ(host.feedback()[Wheel::left].fault_code, 7U);
  EXPECT_EQ(host.enable(now), EnableStatus::failed);
  drives.set_fault(Wheel::left, 0);
  for (int i = 0; i < 20; ++i) step();
  EXPECT_FALSE(host.feedback()[Wheel::left].fault);

  // Silent drives send nothing.
  drives.silent = true;
  const std::size_t sent = bus.sent.size();
  for (int i = 0; i < 100; ++i) step();
  EXPECT_EQ(bus.sent.size(), sent);
}
