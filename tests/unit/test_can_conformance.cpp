// Regression tests for the CAN conformance points of issue #19 (docs/can.md): error frames in
// candump -L logs (read, recorded, replayed), bus health (malformed input with its first
// reason, error frames, cannelloni sequence gaps) counted and described, the SLCAN adapter end
// answering like a Lawicel CANUSB, the CiA 402 drive's watchdog counted from entering
// operation enabled and its error register, +0 for a zero ODrive setpoint, over-large UDP
// datagrams. The third-party view of the same (python-can) is in tests/interop.

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "free_port.hpp"
#include "nav/can/bus_health.hpp"
#include "nav/can/candump_log.hpp"
#include "nav/can/cannelloni.hpp"
#include "nav/can/cia402.hpp"
#include "nav/can/cia402_sim.hpp"
#include "nav/can/drive_config.hpp"
#include "nav/can/loopback.hpp"
#include "nav/can/mapped.hpp"
#include "nav/can/odrive.hpp"
#include "nav/can/slcan.hpp"
#include "nav/can/slcan_adapter.hpp"

using namespace nav::can;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir() {
  auto dir = fs::temp_directory_path() / ("tablenav-conf-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

// A bus whose next poll reports what the test put in.
class ScriptedBus final : public Bus {
 public:
  SendStatus try_send(const CanFrame&) noexcept override { return SendStatus::ok; }
  void poll(Duration, RxBatch& out) noexcept override {
    out.clear();
    for (const CanFrame& f : frames) out.push_frame(f);
    for (const BusEvent& e : events) out.push_event(e.kind, e.detail, e.time);
    frames.clear();
    events.clear();
  }
  int fd() const noexcept override { return -1; }
  const std::string& name() const noexcept override { return name_; }
  std::vector<CanFrame> frames;
  std::vector<BusEvent> events;

 private:
  std::string name_ = "can0";
};

std::vector<std::string> read_lines(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

}  // namespace

// 1. candump -e -L and python-can write error frames with CAN_ERR_FLAG in an 8-digit id.
TEST(CandumpErrorFrames, ParseAsErrorFramesNotAsBadLines) {
  LogRecord r;
  const char* reason = "";
  ASSERT_TRUE(parse_candump_line("(1436509052.249713) can0 20000080#0000000000000000", r, &reason))
      << reason;
  EXPECT_TRUE(r.error_frame);
  EXPECT_EQ(r.frame.id, 0x80U);  // CAN_ERR_BUSERROR
  EXPECT_EQ(r.frame.dlc, 8);
  // python-can's CanutilsLogWriter: no data bytes after the '#'.
  ASSERT_TRUE(parse_candump_line("(1.000000) vcan0 20000080#", r, &reason)) << reason;
  EXPECT_TRUE(r.error_frame);
  EXPECT_EQ(r.frame.dlc, 0);
  // Controller problem with details, lowercase.
  ASSERT_TRUE(parse_candump_line("(1.000000) can0 20000004#0004000000000000", r, &reason));
  EXPECT_EQ(r.frame.id, 0x04U);
  EXPECT_EQ(r.frame.data[1], 0x04);
  // Ordinary frames are unchanged: an extended id below the flag, with or without direction.
  ASSERT_TRUE(parse_candump_line("(1.000000) can0 1FFFFFFF#11 R", r, &reason));
  EXPECT_FALSE(r.error_frame);
  EXPECT_TRUE(r.frame.extended);
  // Still rejected: EFF/RTR flag bits in the id, a remote "error frame", CAN FD.
  EXPECT_FALSE(parse_candump_line("(1.000000) can0 80000080#00", r, &reason));
  EXPECT_FALSE(parse_candump_line("(1.000000) can0 60000080#00", r, &reason));
  EXPECT_FALSE(parse_candump_line("(1.000000) can0 20000080#R", r, &reason));
  EXPECT_FALSE(parse_candump_line("(1.000000) can0 20000080##100", r, &reason));
  // Formatting is the inverse.
  char line[96];
  CanFrame e;
  e.id = 0x80;
  e.dlc = 8;
  const std::size_t n = LogWriter::format_line(1436509052249713, "can0", e, line, true);
  EXPECT_EQ(std::string(line, n), "(1436509052.249713) can0 20000080#0000000000000000\n");
}

TEST(CandumpErrorFrames, RecordedAsCandumpWritesThemAndReplayedAsEvents) {
  const fs::path log = temp_dir() / "errors.log";
  {
    auto inner = std::make_unique<ScriptedBus>();
    ScriptedBus* script = inner.get();
    RecordingBus rec(std::move(inner), log.string());
    const MonoTime t = MonoClock::now();
    script->frames.push_back(make_frame(0x021, {8, 0, 0, 0, 8}));
    script->events.push_back({BusEventKind::error_frame, 0x80, t});
    script->events.push_back({BusEventKind::malformed_input, 3, t});  // not an error frame
    RxBatch b;
    rec.poll(0ms, b);
    rec.flush();
  }
  const auto lines = read_lines(log);
  ASSERT_EQ(lines.size(), 2U);
  EXPECT_NE(lines[0].find(" can0 20000080#0000000000000000"), std::string::npos) << lines[0];
  EXPECT_NE(lines[1].find(" can0 021#0800000008"), std::string::npos) << lines[1];

  // The issue's line: one error frame used to make the whole log unreadable (exit 2).
  std::ofstream(log) << "(1700000000.000000) can0 021#0800000008\n"
                        "(1700000000.001000) can0 20000080#0000000000000000\n"
                        "(1700000000.002000) can0 20000080#\n"
                        "(1700000000.003000) can0 18FF0001#AABB R\n"
                        "(1700000000.004000) can0 7E5#R\n";
  const auto records = read_candump_log(log.string());
  ASSERT_EQ(records.size(), 5U);
  LogReplayBus replay({log.string(), false, ""});
  RxBatch b;
  replay.poll(0ms, b);
  ASSERT_EQ(b.frame_count, 3U);
  int error_frames = 0;
  for (std::size_t i = 0; i < b.event_count; ++i) {
    if (b.events[i].kind == BusEventKind::error_frame) {
      ++error_frames;
      EXPECT_EQ(b.events[i].detail, 0x80U);
    }
  }
  EXPECT_EQ(error_frames, 2);
  BusHealth h;
  fold_bus_events(h, b);
  EXPECT_EQ(h.error_frames, 2U);
  EXPECT_EQ(h.frames_received, 3U);
}

// 2. Bad input is counted with its first reason, and described.
TEST(BusHealthReport, CountsMalformedErrorFramesAndGapsWithTheFirstReason) {
  BusHealth h;
  RxBatch b;
  b.push_frame(make_frame(0x001, {}));
  b.push_event(BusEventKind::malformed_input,
               static_cast<std::uint32_t>(CannelloniStatus::bad_op_code), MonoClock::now());
  b.push_event(BusEventKind::malformed_input, malformed::udp_foreign_sender, MonoClock::now());
  b.push_event(BusEventKind::error_frame, 0x80, MonoClock::now());
  b.push_event(BusEventKind::sequence_gap, 3, MonoClock::now());
  fold_bus_events(h, b);
  EXPECT_EQ(h.malformed_inputs, 2U);
  EXPECT_EQ(h.sequence_gaps, 1U);
  EXPECT_EQ(h.datagrams_missing, 3U);
  EXPECT_EQ(describe_bus_health("udp0", h),
            "udp0: bus health: 1 frames received, 2 malformed (first: op code is not DATA), 1 "
            "error frames, 1 sequence gaps (3 datagrams missing)");
  EXPECT_EQ(describe_bus_health("slcan0", BusHealth{}),
            "slcan0: bus health: 0 frames received, 0 malformed, 0 error frames, 0 sequence gaps");
  // nav-sim's lines at the time: the first of each kind only.
  const auto news = bus_health_news(BusHealth{}, h, "udp0");
  ASSERT_EQ(news.size(), 3U);
  EXPECT_EQ(news[0], "udp0: malformed input dropped: op code is not DATA (further ones counted)");
  EXPECT_EQ(news[2], "udp0: cannelloni sequence gap, 3 datagrams missing (further ones counted)");
  EXPECT_TRUE(bus_health_news(h, h, "udp0").empty());
  EXPECT_STREQ(malformed_reason(malformed::slcan_base +
                                static_cast<std::uint32_t>(SlcanReason::unknown_reply)),
               "SLCAN reply not understood");
}

namespace {

struct RawUdp {
  int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in to{};
  explicit RawUdp(std::uint16_t port) {
    to.sin_family = AF_INET;
    to.sin_port = htons(port);
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  }
  ~RawUdp() { ::close(fd); }
  void send(const std::vector<std::uint8_t>& d) const {
    ASSERT_EQ(
        ::sendto(fd, d.data(), d.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to),
        static_cast<ssize_t>(d.size()));
  }
  void send_frame(const CanFrame& f, std::uint8_t sequence) const {
    std::vector<std::uint8_t> d(32);
    d.resize(encode_cannelloni(std::span<const CanFrame>(&f, 1), sequence, d));
    send(d);
  }
};

BusHealth drain(Bus& bus, std::size_t frames, Duration deadline = 2s) {
  BusHealth h;
  RxBatch b;
  const MonoTime until = MonoClock::now() + deadline;
  while (h.frames_received < frames && MonoClock::now() < until) {
    bus.poll(20ms, b);
    fold_bus_events(h, b);
  }
  bus.poll(20ms, b);
  fold_bus_events(h, b);
  return h;
}

}  // namespace

TEST(BusHealthReport, UdpReportsMalformedDatagramsSequenceGapsAndTooLargeOnes) {
  const std::uint16_t port = nav::test::free_udp_port();
  UdpOptions o;
  o.remote_port = nav::test::free_udp_port();
  o.local_port = port;
  auto bus = open_udp(o);
  RawUdp peer(port);
  // The issue's case: 80 malformed datagrams mid-run, then traffic goes on.
  for (int i = 0; i < 80; ++i) peer.send({2, 7, 0, 0, 0});  // op code 7
  peer.send_frame(make_frame(0x021, {1}), 10);
  peer.send_frame(make_frame(0x021, {2}), 11);
  peer.send_frame(make_frame(0x021, {3}), 15);  // 12, 13, 14 lost
  peer.send_frame(make_frame(0x021, {4}), 15);  // a duplicate: no gap
  peer.send_frame(make_frame(0x021, {5}), 0);   // the sender restarted: no gap
  peer.send_frame(make_frame(0x021, {6}), 1);
  // 5. Larger than the 2048-byte buffer: reported as too large, not as truncated.
  std::vector<std::uint8_t> big(3000, 0);
  big[0] = 2;
  peer.send(big);
  const BusHealth h = drain(*bus, 6);
  EXPECT_EQ(h.frames_received, 6U);
  EXPECT_EQ(h.malformed_inputs, 81U);
  EXPECT_EQ(h.first_malformed_detail, static_cast<std::uint32_t>(CannelloniStatus::bad_op_code));
  EXPECT_EQ(h.sequence_gaps, 1U);
  EXPECT_EQ(h.datagrams_missing, 3U);
  // The last malformed one is the big datagram.
  RawUdp again(port);
  again.send(big);
  RxBatch b;
  const MonoTime until = MonoClock::now() + 2s;
  BusEvent last{};
  while (last.kind != BusEventKind::malformed_input && MonoClock::now() < until) {
    bus->poll(20ms, b);
    for (std::size_t i = 0; i < b.event_count; ++i) last = b.events[i];
  }
  EXPECT_EQ(last.kind, BusEventKind::malformed_input);
  EXPECT_EQ(last.detail, static_cast<std::uint32_t>(CannelloniStatus::too_large));
  EXPECT_STREQ(malformed_reason(last.detail), "datagram larger than 2048 bytes");
}

// 3. The adapter end answers like a Lawicel CANUSB.
TEST(SlcanAdapter, AnswersLawicelCommands) {
  SlcanAdapterState a;
  const auto answer = [&](const char* line) {
    const SlcanCommandResult r = a.handle(line);
    return std::string(r.reply, r.reply_length);
  };
  EXPECT_EQ(answer("V"), "V1013\r");
  EXPECT_EQ(answer("N"), "NNS01\r");
  EXPECT_EQ(answer("C"), "\r") << "a defensive close on a closed channel is not an error";
  EXPECT_EQ(answer("S5"), "\r");
  EXPECT_EQ(a.bitrate_code(), 5);
  EXPECT_EQ(answer("S9"), "\a");
  EXPECT_EQ(answer("F"), "\a") << "status needs an open channel";
  EXPECT_EQ(answer("t0011AA"), "\a") << "closed: nothing goes on the bus";
  EXPECT_FALSE(a.handle("t0011AA").transmit);
  EXPECT_EQ(answer("Z1"), "\r");
  EXPECT_EQ(answer("O"), "\r");
  EXPECT_TRUE(a.is_open());
  EXPECT_EQ(answer("O"), "\a") << "already open";
  EXPECT_EQ(answer("S6"), "\a") << "bit rate only while closed";
  EXPECT_EQ(answer("F"), "F00\r");
  SlcanCommandResult r = a.handle("t02D80000204000000000");
  EXPECT_EQ(std::string(r.reply, r.reply_length), "z\r");
  ASSERT_TRUE(r.transmit);
  EXPECT_EQ(to_string(r.frame), "02D#0000204000000000");
  r = a.handle("T1ABCDEF03010203");
  EXPECT_EQ(std::string(r.reply, r.reply_length), "Z\r");
  EXPECT_EQ(to_string(r.frame), "1ABCDEF0#010203");
  EXPECT_EQ(answer("r0218"), "z\r");
  EXPECT_EQ(answer("R1ABCDEF00"), "Z\r");
  r = a.handle("t12G1AA");
  EXPECT_TRUE(r.malformed);
  EXPECT_EQ(std::string(r.reply, r.reply_length), "\a");
  EXPECT_TRUE(a.handle("Q").malformed);
  EXPECT_EQ(a.handle("").reply_length, 0U) << "bare CR: no answer";
  // Frames for the host carry the Z1 stamp (4 hex digits of ms, < 60000).
  char out[40];
  const std::size_t n = a.encode_for_host(make_frame(0x021, {1}), MonoTime{} + 61234ms, out);
  EXPECT_EQ(std::string(out, n),
            "t021101"
            "04D2"
            "\r");  // 1234 ms
  EXPECT_EQ(answer("C"), "\r");
  EXPECT_EQ(a.encode_for_host(make_frame(0x021, {1}), MonoClock::now(), out), 0U);
  EXPECT_EQ(answer("L"), "\r");
  EXPECT_EQ(answer("t0011AA"), "\a") << "listen only";
}

TEST(SlcanAdapter, OverAPtyOurHostOpensItAndFramesFlowOnlyWhileOpen) {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(::grantpt(master), 0);
  ASSERT_EQ(::unlockpt(master), 0);
  const std::string slave = ::ptsname(master);
  SlcanAdapterBus adapter(master, "slcan0");
  // A drive frame before the host opened the channel is not forwarded.
  EXPECT_EQ(adapter.try_send(make_frame(0x001, {0, 0, 0, 0, 1})), SendStatus::ok);
  SlcanOptions o;
  o.tty = slave;
  auto host = open_slcan(o);  // C, S5, O
  RxBatch b;
  const MonoTime until = MonoClock::now() + 2s;
  while (!adapter.state().is_open() && MonoClock::now() < until) adapter.poll(10ms, b);
  ASSERT_TRUE(adapter.state().is_open());
  EXPECT_EQ(adapter.counts().dropped_closed, 1U);
  EXPECT_EQ(adapter.counts().refused, 0U) << "C, S5 and O all answered CR";
  ASSERT_EQ(host->try_send(make_frame(0x02D, {0, 0, 0x20, 0x40, 0, 0, 0, 0})), SendStatus::ok);
  std::vector<CanFrame> got;
  const MonoTime until2 = MonoClock::now() + 2s;
  while (got.empty() && MonoClock::now() < until2) {
    adapter.poll(10ms, b);
    for (std::size_t i = 0; i < b.frame_count; ++i) got.push_back(b.frames[i]);
  }
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(to_string(got[0]), "02D#0000204000000000");
  // The drive's answer reaches the host; the host's health stays clean (z, CR acks ignored).
  EXPECT_EQ(adapter.try_send(make_frame(0x001, {0, 0, 0, 0, 8})), SendStatus::ok);
  BusHealth h;
  const MonoTime until3 = MonoClock::now() + 2s;
  while (h.frames_received == 0 && MonoClock::now() < until3) {
    host->poll(10ms, b);
    fold_bus_events(h, b);
  }
  EXPECT_EQ(h.frames_received, 1U);
  EXPECT_EQ(h.malformed_inputs, 0U);
  EXPECT_EQ(h.adapter_errors, 0U);
}

// 4. CiA 402: enabled over SDO writes of 0x6040 (no RPDO ever), the watchdog counts from
// entering operation enabled; 0x1001 reads what the EMCY said.
TEST(Cia402SimulatedDrive, WatchdogCountsFromEnablingAndTheErrorRegisterFollowsTheEmcy) {
  auto ends = make_loopback_pair();  // not a structured binding: lambdas capture these
  std::unique_ptr<Bus>& host_end = ends.first;
  std::unique_ptr<Bus>& drive_end = ends.second;
  cia402::SimulatedDrive d({5, 0.1, cia402::WatchdogReaction::quick_stop});
  MonoTime now = MonoTime{} + 1000s;
  RxBatch b;
  std::vector<CanFrame> from_drive;
  const auto step = [&] {
    drive_end->poll(0ms, b);
    for (std::size_t k = 0; k < b.frame_count; ++k) d.handle(b.frames[k], now, *drive_end);
    d.update(now, *drive_end);
    host_end->poll(0ms, b);
    for (std::size_t k = 0; k < b.frame_count; ++k) from_drive.push_back(b.frames[k]);
    now += 1ms;
  };
  const auto sdo_write = [&](std::uint16_t index, std::uint32_t v, int size) {
    host_end->try_send(cia402::sdo_download(5, index, 0, v, size));
    step();
  };
  step();  // boot-up
  host_end->try_send(cia402::nmt(cia402::NmtCommand::start, 5));
  step();
  // An RPDO long ago would have made the old watchdog fire at once... but RPDOs need a mapped
  // PDO; the plain case of the issue: no RPDO ever, enabled over SDO.
  for (const int cw : {0x06, 0x07, 0x0F}) sdo_write(0x6040, static_cast<std::uint32_t>(cw), 2);
  ASSERT_EQ(d.power_state(), cia402::PowerState::operation_enabled);
  const MonoTime enabled = d.enabled_at();
  for (int i = 0; i < 99; ++i) step();
  EXPECT_EQ(d.power_state(), cia402::PowerState::operation_enabled)
      << "the watchdog fired " << seconds(now - enabled) << " s after enabling";
  EXPECT_EQ(d.error_register(), 0);
  while (d.power_state() == cia402::PowerState::operation_enabled && now - enabled < 1s) step();
  const double after = seconds(now - enabled);
  EXPECT_GT(after, 0.1);
  EXPECT_LE(after, 0.103);
  EXPECT_EQ(d.power_state(), cia402::PowerState::quick_stop_active);
  step();
  // EMCY 0x8250 with error register 0x11 (communication + generic); 0x1001 says the same.
  const CanFrame* emcy = nullptr;
  for (const CanFrame& f : from_drive) {
    if (f.id == 0x085) emcy = &f;
  }
  ASSERT_NE(emcy, nullptr);
  EXPECT_EQ(to_string(*emcy), "085#5082110000000000");
  host_end->try_send(cia402::sdo_upload(5, 0x1001, 0));
  from_drive.clear();
  step();
  cia402::SdoReply r;
  bool replied = false;
  for (const CanFrame& f : from_drive) replied = replied || cia402::decode_sdo_reply(f, 5, r);
  ASSERT_TRUE(replied);
  ASSERT_EQ(r.kind, cia402::SdoReplyKind::upload_ok);
  EXPECT_EQ(r.value, 0x11U);
  EXPECT_EQ(r.size, 1);
  // Recovery (disable voltage, then up again) clears it and says so: EMCY 0x0000.
  from_drive.clear();
  for (const int cw : {0x00, 0x06, 0x07, 0x0F})
    sdo_write(0x6040, static_cast<std::uint32_t>(cw), 2);
  step();
  EXPECT_EQ(d.power_state(), cia402::PowerState::operation_enabled);
  EXPECT_EQ(d.error_register(), 0);
  bool reset = false;
  for (const CanFrame& f : from_drive) reset = reset || to_string(f) == "085#0000000000000000";
  EXPECT_TRUE(reset);
}

// 5. The left wheel's zero (sign −1) goes out as +0, not −0.0f (00D#0000008000000000).
TEST(ZeroSetpoints, GoOutAsPositiveZero) {
  EXPECT_EQ(to_string(odrive::set_input_vel(0, -0.0f)), "00D#0000000000000000");
  EXPECT_EQ(to_string(odrive::set_input_vel(0, 0.0f, -0.0f)), "00D#0000000000000000");
  auto ends = make_loopback_pair();  // not a structured binding: lambdas capture these
  std::unique_ptr<Bus>& host_end = ends.first;
  std::unique_ptr<Bus>& drive_end = ends.second;
  const DriveConfig c = load_drive_config_string(R"(format: tablenav-drives/1
protocol: odrive
wheel: {diameter_mm: 72}
left: {node: 0, sign: -1}
right: {node: 1, sign: 1}
)",
                                                 "odrive.yaml");
  odrive::OdriveDrives drives(*host_end, c);
  ASSERT_EQ(drives.send_velocity(0.0, -0.0), SendStatus::ok);
  RxBatch b;
  drive_end->poll(0ms, b);
  ASSERT_EQ(b.frame_count, 2U);
  EXPECT_EQ(to_string(b.frames[0]), "00D#0000000000000000");
  EXPECT_EQ(to_string(b.frames[1]), "02D#0000000000000000");
}

// Found by the end-to-end test of point 2: 80 malformed datagrams ahead of the drives' frames
// must not hold those frames back for several cycles (the odometry went stale, the robot
// stopped). One WheelDrives::poll takes them all.
TEST(BusHealthReport, ABurstOfMalformedDatagramsDoesNotDelayTheFramesBehindIt) {
  const std::uint16_t port = nav::test::free_udp_port();
  UdpOptions o;
  o.remote_port = nav::test::free_udp_port();
  o.local_port = port;
  auto bus = open_udp(o);
  const DriveConfig c = load_drive_config_string(R"(format: tablenav-drives/1
protocol: odrive
wheel: {diameter_mm: 72}
left: {node: 0, sign: -1}
right: {node: 1, sign: 1}
)",
                                                 "odrive.yaml");
  odrive::OdriveDrives drives(*bus, c);
  RawUdp peer(port);
  for (int i = 0; i < 80; ++i) peer.send({2, 7, 0, 0, 0});
  peer.send_frame(odrive::encoder_estimates_frame(1, {1.0f, 0.5f}), 1);
  pollfd p{bus->fd(), POLLIN, 0};
  ASSERT_EQ(::poll(&p, 1, 1000), 1);
  ::usleep(20000);  // all 81 datagrams in the socket
  drives.poll(Duration::zero());
  EXPECT_EQ(drives.feedback().bus.malformed_inputs, 80U);
  EXPECT_TRUE(drives.feedback()[Wheel::right].has_odometry) << "in the same poll";
}

// More error frames in a row than a batch has room for events: all counted in one poll, the
// frame after them not held back.
TEST(CandumpErrorFrames, ARunOfErrorFramesIsCountedWhole) {
  const fs::path log = temp_dir() / "many-errors.log";
  {
    std::ofstream out(log);
    for (int i = 0; i < 40; ++i) out << "(1700000000.000000) can0 20000080#0000000000000000\n";
    out << "(1700000000.000100) can0 029#0000803F0000003F\n";  // node 1 encoder estimates
  }
  LogReplayBus replay({log.string(), false, ""});
  const DriveConfig c = load_drive_config_string(R"(format: tablenav-drives/1
protocol: odrive
wheel: {diameter_mm: 72}
left: {node: 0, sign: -1}
right: {node: 1, sign: 1}
)",
                                                 "odrive.yaml");
  odrive::OdriveDrives drives(replay, c);
  drives.poll(Duration::zero());
  EXPECT_EQ(drives.feedback().bus.error_frames, 40U);
  EXPECT_EQ(drives.feedback().bus.frames_received, 1U);
  EXPECT_TRUE(drives.feedback()[Wheel::right].has_odometry);
}
