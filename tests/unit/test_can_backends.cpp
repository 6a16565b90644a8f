// Bus backends over real descriptors: the in-process loopback, SLCAN over a pty pair,
// cannelloni over UDP on 127.0.0.1, SocketCAN's error path, candump -L record and replay
// (checked with can-utils' log2long).

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "free_port.hpp"
#include "nav/can/bus_spec.hpp"
#include "nav/can/candump_log.hpp"
#include "nav/can/cannelloni.hpp"
#include "nav/can/loopback.hpp"
#include "nav/can/odrive.hpp"
#include "nav/can/slcan.hpp"
#include "nav/can/socketcan.hpp"
#include "nav/core/error.hpp"

using namespace nav::can;
using namespace std::chrono_literals;

namespace {

// Polls until `want` frames arrived or the deadline passed (no fixed sleeps).
std::vector<CanFrame> receive(Bus& bus, std::size_t want, std::vector<BusEvent>* events = nullptr,
                              Duration deadline = 2s) {
  std::vector<CanFrame> got;
  RxBatch batch;
  const MonoTime until = MonoClock::now() + deadline;
  while (got.size() < want && MonoClock::now() < until) {
    bus.poll(20ms, batch);
    for (std::size_t i = 0; i < batch.frame_count; ++i) got.push_back(batch.frames[i]);
    if (events != nullptr) {
      for (std::size_t i = 0; i < batch.event_count; ++i) events->push_back(batch.events[i]);
    }
  }
  return got;
}

bool has_event(const std::vector<BusEvent>& events, BusEventKind kind) {
  for (const BusEvent& e : events) {
    if (e.kind == kind) return true;
  }
  return false;
}

std::filesystem::path temp_dir() {
  auto dir =
      std::filesystem::temp_directory_path() / ("tablenav-can-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

// Free ports, fixed per process (the peers must know each other's port).
std::uint16_t test_port(int k) {
  static const std::array<std::uint16_t, 3> ports = {
      nav::test::free_udp_port(), nav::test::free_udp_port(), nav::test::free_udp_port()};
  return ports[static_cast<std::size_t>(k)];
}

struct Pty {
  int master = -1;
  std::string slave;
  Pty() {
    master = ::posix_openpt(O_RDWR | O_NOCTTY);
    if (master < 0 || ::grantpt(master) != 0 || ::unlockpt(master) != 0) return;
    slave = ::ptsname(master);
    ::fcntl(master, F_SETFL, ::fcntl(master, F_GETFL) | O_NONBLOCK);
  }
  ~Pty() { close_master(); }
  void close_master() {
    if (master >= 0) ::close(master);
    master = -1;
  }
  // Reads from the adapter side until `text` has arrived or the deadline passed.
  std::string read_until(const std::string& text, Duration deadline = 2s) {
    std::string got;
    const MonoTime until = MonoClock::now() + deadline;
    while (got.find(text) == std::string::npos && MonoClock::now() < until) {
      pollfd p{master, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0) continue;
      char buf[256];
      const ssize_t r = ::read(master, buf, sizeof buf);
      if (r > 0) got.append(buf, static_cast<std::size_t>(r));
    }
    return got;
  }
  void write(const std::string& s) const {
    ASSERT_EQ(::write(master, s.data(), s.size()), static_cast<ssize_t>(s.size()));
  }
};

}  // namespace

TEST(LoopbackBus, DeliversBothWaysWithTimestampsAndBackpressure) {
  auto [a, b] = make_loopback_pair({.capacity = 4});
  const MonoTime before = MonoClock::now();
  ASSERT_EQ(a->try_send(odrive::set_input_vel(1, 2.5f)), SendStatus::ok);
  ASSERT_EQ(b->try_send(make_frame(0x021, {1})), SendStatus::ok);
  auto got = receive(*b, 1);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(to_string(got[0]), "02D#0000204000000000");
  EXPECT_GE(got[0].time, before);
  got = receive(*a, 1);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].id, 0x021U);
  // A full ring is transient back-pressure, like ENOBUFS.
  for (int i = 0; i < 4; ++i) ASSERT_EQ(a->try_send(make_frame(0x100, {})), SendStatus::ok);
  EXPECT_EQ(a->try_send(make_frame(0x100, {})), SendStatus::would_block);
  EXPECT_EQ(a->try_send(make_frame(0x800, {})), SendStatus::invalid);
  // Readiness is visible on the descriptor.
  pollfd p{b->fd(), POLLIN, 0};
  EXPECT_EQ(::poll(&p, 1, 0), 1);
  EXPECT_EQ(receive(*b, 4).size(), 4U);
  RxBatch batch;
  b->poll(0ms, batch);
  EXPECT_EQ(batch.frame_count, 0U);
  EXPECT_EQ(::poll(&p, 1, 0), 0);
}

TEST(SlcanBus, TalksLawicelOverAPty) {
  Pty pty;
  ASSERT_GE(pty.master, 0);
  SlcanOptions options;
  options.tty = pty.slave;
  options.bitrate = 500000;
  auto bus = open_slcan(options);
  // Adapter set-up: close, bit rate, open.
  EXPECT_EQ(pty.read_until("O\r"), "C\rS6\rO\r");
  pty.write("\r\r\r");

  ASSERT_EQ(bus->try_send(odrive::set_input_vel(1, 2.5f)), SendStatus::ok);
  EXPECT_EQ(pty.read_until("\r"), "t02D80000204000000000\r");

  // Received frames in two dialects (lowercase, timestamp, LF), status, a rejected command.
  pty.write("z\rt0218000800000800010012AB\nt0292aabb\rF24\r\a");
  std::vector<BusEvent> events;
  const auto got = receive(*bus, 2, &events);
  ASSERT_EQ(got.size(), 2U);
  EXPECT_EQ(to_string(got[0]), "021#0008000008000100");
  EXPECT_EQ(to_string(got[1]), "029#AABB");
  (void)receive(*bus, 1, &events, 100ms);  // the status may arrive in a later read
  EXPECT_TRUE(has_event(events, BusEventKind::adapter_status));
  EXPECT_TRUE(has_event(events, BusEventKind::error_passive));
  EXPECT_TRUE(has_event(events, BusEventKind::adapter_error));

  pty.write("t12G1AA\r");
  events.clear();
  (void)receive(*bus, 1, &events, 200ms);
  EXPECT_TRUE(has_event(events, BusEventKind::malformed_input));

  // Unplugging the adapter is reported, and sends fail from then on.
  pty.close_master();
  events.clear();
  (void)receive(*bus, 1, &events, 500ms);
  EXPECT_TRUE(has_event(events, BusEventKind::device_lost));
  EXPECT_EQ(bus->try_send(make_frame(0x123, {})), SendStatus::io_error);
}

TEST(SlcanBus, OpenFailuresAreClearErrors) {
  SlcanOptions options;
  options.tty = "/nonexistent/ttyACM9";
  try {
    open_slcan(options);
    FAIL() << "opened a missing tty";
  } catch (const nav::Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "slcan:/nonexistent/ttyACM9: cannot open: No such file or directory");
  }
  options.tty = "/dev/null";  // not a terminal
  EXPECT_THROW(open_slcan(options), nav::Error);
}

TEST(UdpBus, ExchangesCannelloniDatagramsOnLoopback) {
  UdpOptions left;
  left.remote_port = test_port(0);
  left.local_port = test_port(1);
  UdpOptions right;
  right.remote_port = test_port(1);
  right.local_port = test_port(0);
  auto a = open_udp(left);
  auto b = open_udp(right);
  ASSERT_EQ(a->try_send(odrive::set_input_vel(1, -2.5f, 0.25f)), SendStatus::ok);
  ASSERT_EQ(a->try_send(make_frame(0x1ABCDEF0, {1, 2, 3}, true)), SendStatus::ok);
  auto got = receive(*b, 2);
  ASSERT_EQ(got.size(), 2U);
  EXPECT_EQ(to_string(got[0]), "02D#000020C00000803E");
  EXPECT_EQ(to_string(got[1]), "1ABCDEF0#010203");
  ASSERT_EQ(b->try_send(make_frame(0x021, {9})), SendStatus::ok);
  got = receive(*a, 1);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].id, 0x021U);

  // A malformed datagram from the remote host, and one from another host: both dropped and
  // reported, neither becomes a frame.
  const int raw = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(raw, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(test_port(0));
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const std::uint8_t bad[] = {3, 0, 0, 0, 0};
  ASSERT_EQ(::sendto(raw, bad, sizeof bad, 0, reinterpret_cast<sockaddr*>(&to), sizeof to), 5);
  std::vector<BusEvent> events;
  EXPECT_TRUE(receive(*b, 1, &events, 300ms).empty());
  ASSERT_TRUE(has_event(events, BusEventKind::malformed_input));
  EXPECT_EQ(events[0].detail, static_cast<std::uint32_t>(CannelloniStatus::bad_version));
  ::close(raw);

  const int stranger = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in from{};
  from.sin_family = AF_INET;
  from.sin_addr.s_addr = htonl(0x7F000002);  // 127.0.0.2
  ASSERT_EQ(::bind(stranger, reinterpret_cast<sockaddr*>(&from), sizeof from), 0);
  std::array<std::uint8_t, 32> dgram{};
  const CanFrame f = make_frame(0x021, {1});
  const std::size_t n = encode_cannelloni(std::span<const CanFrame>(&f, 1), 0, dgram);
  ASSERT_EQ(::sendto(stranger, dgram.data(), n, 0, reinterpret_cast<sockaddr*>(&to), sizeof to),
            static_cast<ssize_t>(n));
  events.clear();
  EXPECT_TRUE(receive(*b, 1, &events, 300ms).empty());
  EXPECT_TRUE(has_event(events, BusEventKind::malformed_input));
  ::close(stranger);
}

TEST(UdpBus, BindConflictIsAClearError) {
  UdpOptions o;
  o.remote_port = test_port(2);
  o.local_port = test_port(2);
  auto first = open_udp(o);
  try {
    open_udp(o);
    FAIL() << "bound the same port twice";
  } catch (const nav::Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot bind local port"), std::string::npos) << e.what();
  }
}

TEST(SocketCanBus, KernelWithoutCanGivesAClearMessage) {
  const int probe = ::socket(PF_CAN, SOCK_RAW, 1 /* CAN_RAW */);
  const int probe_errno = errno;
  if (probe >= 0) ::close(probe);
  SocketCanOptions options;
  options.interface = "navtest9";
  try {
    open_socketcan(options);
    FAIL() << "opened a CAN interface that does not exist";
  } catch (const nav::Error& e) {
    const std::string what = e.what();
    if (probe < 0 && probe_errno == EAFNOSUPPORT) {
      EXPECT_EQ(what,
                "socketcan:navtest9: this kernel has no SocketCAN support (socket(PF_CAN, "
                "SOCK_RAW, CAN_RAW): Address family not supported by protocol); load the can "
                "and can_raw modules, or use slcan:TTY or udp:HOST:PORT");
    } else {
      EXPECT_NE(what.find("socketcan:navtest9: "), std::string::npos) << what;
    }
  }
  // Through the spec parser, as the tools open it.
  EXPECT_THROW(open_bus(parse_bus_spec("socketcan:navtest9")), nav::Error);
  EXPECT_THROW(open_bus(parse_bus_spec("sim")), nav::Error);
}

TEST(CandumpLog, RecordingIsAcceptedByLog2longAndReplays) {
  const auto dir = temp_dir();
  const std::string log = (dir / "rec.log").string();
  const std::vector<CanFrame> sent = {
      odrive::set_input_vel(1, 2.5f),
      odrive::set_axis_state(1, odrive::AxisState::closed_loop_control),
      odrive::request_encoder_estimates(0)};
  const std::vector<CanFrame> received = {make_frame(0x021, {0, 0, 0, 0, 8, 0, 0, 0}),
                                          make_frame(0x1FFFFFFF, {0xFF}, true)};
  {
    auto [a, peer] = make_loopback_pair();
    RecordingBus bus(std::move(a), log);
    for (const CanFrame& f : sent) ASSERT_EQ(bus.try_send(f), SendStatus::ok);
    for (const CanFrame& f : received) ASSERT_EQ(peer->try_send(f), SendStatus::ok);
    EXPECT_EQ(receive(bus, received.size()).size(), received.size());
  }
  std::ifstream in(log);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 5U);
  EXPECT_NE(lines[0].find(") sim0 02D#0000204000000000"), std::string::npos) << lines[0];
  EXPECT_EQ(lines[0][0], '(');
  EXPECT_EQ(lines[0].find(')') - lines[0].find('.'), 7U) << "six fractional digits";

  // can-utils reads it: log2long prints one long-format line per frame and exits 0.
  const std::string out = (dir / "long.txt").string();
  const int rc = std::system(("log2long < " + log + " > " + out).c_str());
  ASSERT_EQ(rc, 0) << "log2long rejected " << log;
  std::ifstream long_in(out);
  std::stringstream long_text;
  long_text << long_in.rdbuf();
  EXPECT_NE(long_text.str().find("02D   [8]  00 00 20 40 00 00 00 00"), std::string::npos)
      << long_text.str();
  EXPECT_NE(long_text.str().find("remote request"), std::string::npos) << long_text.str();
  EXPECT_NE(long_text.str().find("1FFFFFFF   [1]  FF"), std::string::npos) << long_text.str();

  // Replay: every recorded frame comes back in order, with the recorded spacing.
  LogReplayOptions replay;
  replay.path = log;
  replay.paced = false;
  replay.sent_log_path = (dir / "sent.log").string();
  LogReplayBus bus(replay);
  EXPECT_EQ(bus.name(), "sim0");
  std::vector<BusEvent> events;
  const auto got = receive(bus, 5, &events);
  ASSERT_EQ(got.size(), 5U);
  EXPECT_EQ(got[0], sent[0]);
  EXPECT_EQ(got[2], sent[2]);
  EXPECT_EQ(got[4], received[1]);
  RxBatch batch;
  bus.poll(0ms, batch);
  EXPECT_TRUE(bus.finished());
  EXPECT_TRUE(has_event(events, BusEventKind::end_of_log) ||
              (batch.event_count == 1 && batch.events[0].kind == BusEventKind::end_of_log));
  ASSERT_EQ(bus.try_send(sent[0]), SendStatus::ok);
  bus.flush();
  const auto echoed = read_candump_log(replay.sent_log_path);
  ASSERT_EQ(echoed.size(), 1U);
  EXPECT_EQ(echoed[0].frame, sent[0]);
  std::filesystem::remove_all(dir);
}

TEST(CandumpLog, PacedReplayKeepsTheRecordedSpacing) {
  const auto dir = temp_dir();
  const std::string log = (dir / "paced.log").string();
  {
    std::ofstream out(log);
    out << "(1000000000.000000) can0 001#01\n(1000000000.040000) can0 001#02\n";
  }
  LogReplayBus bus({.path = log, .paced = true, .sent_log_path = ""});
  const MonoTime start = MonoClock::now();
  const auto got = receive(bus, 2);
  ASSERT_EQ(got.size(), 2U);
  EXPECT_GE(seconds(got[1].time - got[0].time), 0.039);
  EXPECT_GE(seconds(MonoClock::now() - start), 0.039);
  std::filesystem::remove_all(dir);
}

// Stepped replay: cycles as recorded (received frames, then the host's sends), on the log's
// clock, never waiting; the replayed sends are checked against the recorded ones.
TEST(CandumpLog, SteppedReplayFollowsTheRecordedCycles) {
  const auto dir = temp_dir();
  const std::string log = (dir / "cycles.log").string();
  {
    std::ofstream out(log);
    out << "(1000000000.000000) can0 00D#01\n"   // cycle 0: nothing received, one send
        << "(1000000000.015000) can0 009#A1\n"   // cycle 1: two received
        << "(1000000000.016000) can0 029#A2\n"   //
        << "(1000000000.020000) can0 00D#02\n"   //   two sent
        << "(1000000000.020100) can0 02D#02\n"   //
        << "(1000000000.025000) can0 00D#03\n"   // cycle 2: late, nothing received
        << "(1000000000.055000) can0 009#B1\n";  // the tail: received, never answered
  }
  // Frames with command 0x0D are the host's.
  const HostFrameTest host = [](const void*, const CanFrame& f) { return (f.id & 0x1F) == 0x0D; };
  LogReplayBus bus({.path = log, .paced = true, .sent_log_path = ""});
  bus.step_by_cycles(host, nullptr);
  RxBatch batch;
  const MonoTime wall_start = MonoClock::now();

  const MonoTime t0 = bus.begin_cycle();
  EXPECT_EQ(bus.begin_cycle(), t0) << "one time per cycle";
  bus.poll(100ms, batch);
  EXPECT_EQ(batch.frame_count, 0U);
  EXPECT_EQ(bus.try_send(make_frame(0x00D, {0x01})), SendStatus::ok);
  bus.end_cycle(0.02);

  const MonoTime t1 = bus.begin_cycle();
  EXPECT_NEAR(seconds(t1 - t0), 0.020, 1e-9);
  bus.poll(100ms, batch);
  ASSERT_EQ(batch.frame_count, 2U);
  EXPECT_EQ(batch.frames[0], make_frame(0x009, {0xA1}));
  EXPECT_NEAR(seconds(batch.frames[0].time - t0), 0.015, 1e-9);
  EXPECT_EQ(batch.frames[1], make_frame(0x029, {0xA2}));
  bus.poll(100ms, batch);
  EXPECT_EQ(batch.frame_count, 0U) << "the next cycle's frames wait for it";
  EXPECT_EQ(bus.try_send(make_frame(0x00D, {0x02})), SendStatus::ok);
  EXPECT_EQ(bus.try_send(make_frame(0x02D, {0x02})), SendStatus::ok);
  bus.end_cycle(0.02);

  const MonoTime t2 = bus.begin_cycle();
  EXPECT_NEAR(seconds(t2 - t0), 0.025, 1e-9) << "the recorded cycle started late";
  bus.poll(0ms, batch);
  EXPECT_EQ(batch.frame_count, 0U);
  EXPECT_EQ(bus.try_send(make_frame(0x00D, {0x7F})), SendStatus::ok);  // not what was recorded
  bus.end_cycle(0.02);

  // Past the last recorded send: the tail, then silence, time going on by the period.
  EXPECT_EQ(bus.recorded_sends_left(), 0U);
  const MonoTime t3 = bus.begin_cycle();
  EXPECT_NEAR(seconds(t3 - t0), 0.055, 1e-9) << "the last record's time";
  bus.poll(0ms, batch);
  ASSERT_EQ(batch.frame_count, 1U);
  EXPECT_EQ(batch.frames[0], make_frame(0x009, {0xB1}));
  ASSERT_EQ(batch.event_count, 1U);
  EXPECT_EQ(batch.events[0].kind, BusEventKind::end_of_log);
  bus.end_cycle(0.02);
  EXPECT_NEAR(seconds(bus.begin_cycle() - t0), 0.075, 1e-9);
  bus.poll(0ms, batch);
  EXPECT_EQ(batch.frame_count + batch.event_count, 0U);
  bus.end_cycle(0.02);

  const ReplayMatch& m = bus.match();
  EXPECT_EQ(m.cycles, 3U);
  EXPECT_EQ(m.cycles_matched, 2U);
  EXPECT_EQ(m.frames_sent, 4U);
  EXPECT_EQ(m.frames_unmatched, 1U);
  // Polls with 100 ms timeouts on cycles with nothing due: a waiting replay would take 200 ms.
  EXPECT_LT(seconds(MonoClock::now() - wall_start), 0.19) << "a stepped replay never waits";
  std::filesystem::remove_all(dir);
}

TEST(CandumpLog, BadLinesAreReportedWithFileAndLine) {
  const auto dir = temp_dir();
  const std::string log = (dir / "bad.log").string();
  {
    std::ofstream out(log);
    out << "(1000000000.000000) can0 001#01\n(1000000000.04) can0 001#02\n";
  }
  try {
    read_candump_log(log);
    FAIL();
  } catch (const nav::Error& e) {
    EXPECT_EQ(
        std::string(e.what()),
        log + ":2:1: error: not a candump -L line: timestamp must have six fractional digits");
  }
  std::filesystem::remove_all(dir);
}
