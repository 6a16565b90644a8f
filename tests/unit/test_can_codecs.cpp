// Pure codecs of nav::can: compact frame text, ODrive CAN Simple, SLCAN, cannelloni v2,
// candump -L lines and bus specs.

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "nav/can/bus_spec.hpp"
#include "nav/can/candump_log.hpp"
#include "nav/can/cannelloni.hpp"
#include "nav/can/cia402.hpp"
#include "nav/can/odrive.hpp"
#include "nav/can/slcan.hpp"
#include "nav/core/error.hpp"

using namespace nav::can;

namespace {

CanFrame compact(const char* text) {
  CanFrame f;
  EXPECT_TRUE(parse_compact(text, std::strlen(text), f)) << text;
  return f;
}

std::vector<CanFrame> random_frames(std::mt19937& rng, std::size_t n) {
  std::vector<CanFrame> out;
  for (std::size_t i = 0; i < n; ++i) {
    CanFrame f;
    f.extended = rng() % 2 == 0;
    f.rtr = rng() % 5 == 0;
    f.id = static_cast<std::uint32_t>(rng()) & (f.extended ? kExtendedIdMask : kStandardIdMask);
    f.dlc = static_cast<std::uint8_t>(rng() % 9);
    if (!f.rtr) {
      for (std::size_t k = 0; k < f.dlc; ++k) f.data[k] = static_cast<std::uint8_t>(rng());
    }
    out.push_back(f);
  }
  return out;
}

}  // namespace

TEST(CanFrame, CompactFormMatchesCanUtils) {
  EXPECT_EQ(to_string(make_frame(0x02D, {0, 0, 0x20, 0x40, 0, 0, 0, 0})), "02D#0000204000000000");
  EXPECT_EQ(to_string(make_frame(0x12345678, {0x11}, true)), "12345678#11");
  CanFrame rtr = make_frame(0x123, {});
  rtr.rtr = true;
  EXPECT_EQ(to_string(rtr), "123#R");
  rtr.dlc = 8;
  EXPECT_EQ(to_string(rtr), "123#R8");
  EXPECT_EQ(to_string(make_frame(0x7FF, {})), "7FF#");
  EXPECT_EQ(compact("02d#00.00.20.40"), make_frame(0x02D, {0, 0, 0x20, 0x40}));
  CanFrame f;
  EXPECT_FALSE(parse_compact("800#00", 6, f));                   // 11-bit id out of range
  EXPECT_FALSE(parse_compact("12#00", 5, f));                    // id must be 3 or 8 digits
  EXPECT_FALSE(parse_compact("123#0", 5, f));                    // half a byte
  EXPECT_FALSE(parse_compact("123#001122334455667788", 22, f));  // nine bytes
  EXPECT_FALSE(parse_compact("123#R9", 6, f));
}

// The acceptance frames of the ODrive CAN Simple layout.
TEST(Odrive, SetInputVelIsByteExact) {
  EXPECT_EQ(to_string(odrive::set_input_vel(1, 2.5f)), "02D#0000204000000000");
  EXPECT_EQ(to_string(odrive::set_input_vel(1, -2.5f, 0.25f)), "02D#000020C00000803E");
  EXPECT_EQ(to_string(odrive::set_axis_state(1, odrive::AxisState::closed_loop_control)),
            "027#08000000");
  EXPECT_EQ(to_string(odrive::set_axis_state(0, odrive::AxisState::idle)), "007#01000000");
  EXPECT_EQ(to_string(odrive::set_controller_mode(1, odrive::ControlMode::velocity,
                                                  odrive::InputMode::vel_ramp)),
            "02B#0200000002000000");
  EXPECT_EQ(to_string(odrive::clear_errors(3)), "078#00");
  EXPECT_EQ(to_string(odrive::request_encoder_estimates(1)), "029#R8");
  EXPECT_EQ(odrive::arbitration_id(63, odrive::Command::clear_errors), 0x7F8U);
}

TEST(Odrive, DecodesHeartbeatAndEncoderEstimates) {
  odrive::Heartbeat hb;
  ASSERT_TRUE(odrive::decode_heartbeat(compact("021#0008000008000100"), hb));
  EXPECT_EQ(hb.axis_error, 0x800U);  // watchdog timer expired
  EXPECT_EQ(hb.axis_state, odrive::AxisState::closed_loop_control);
  EXPECT_TRUE(hb.trajectory_done);
  EXPECT_FALSE(odrive::decode_heartbeat(compact("021#0000"), hb));  // too short
  EXPECT_FALSE(odrive::decode_heartbeat(compact("029#0000000000000000"), hb));

  odrive::EncoderEstimates est;
  // pos 1.5 rev (0x3FC00000), vel -2.0 rev/s (0xC0000000).
  ASSERT_TRUE(odrive::decode_encoder_estimates(compact("029#0000C03F000000C0"), est));
  EXPECT_FLOAT_EQ(est.pos_rev, 1.5f);
  EXPECT_FLOAT_EQ(est.vel_rev_s, -2.0f);
  EXPECT_EQ(to_string(odrive::encoder_estimates_frame(1, est)), "029#0000C03F000000C0");

  float vel = 0, torque = 0;
  ASSERT_TRUE(odrive::decode_set_input_vel(odrive::set_input_vel(2, -2.5f, 0.25f), vel, torque));
  EXPECT_FLOAT_EQ(vel, -2.5f);
  EXPECT_FLOAT_EQ(torque, 0.25f);
}

TEST(Cia402, FramesAndStatuswordTable) {
  EXPECT_EQ(to_string(cia402::nmt(cia402::NmtCommand::start, 5)), "000#0105");
  // Expedited writes: 0x2F one byte, 0x2B two, 0x23 four.
  EXPECT_EQ(to_string(cia402::sdo_download(5, 0x6060, 0, 3, 1)), "605#2F60600003000000");
  EXPECT_EQ(to_string(cia402::sdo_download(5, 0x1017, 0, 100, 2)), "605#2B17100064000000");
  EXPECT_EQ(to_string(cia402::sdo_download(5, 0x1600, 1, 0x60400010, 4)), "605#2300160110004060");
  EXPECT_EQ(to_string(cia402::rpdo1(5, 0x000F, -1000)), "205#0F0018FCFFFF");
  using cia402::PowerState;
  EXPECT_EQ(cia402::decode_statusword(0x0000), PowerState::not_ready_to_switch_on);
  EXPECT_EQ(cia402::decode_statusword(0x0250), PowerState::switch_on_disabled);
  EXPECT_EQ(cia402::decode_statusword(0x0231), PowerState::ready_to_switch_on);
  EXPECT_EQ(cia402::decode_statusword(0x0233), PowerState::switched_on);
  EXPECT_EQ(cia402::decode_statusword(0x0237), PowerState::operation_enabled);
  EXPECT_EQ(cia402::decode_statusword(0x0217), PowerState::quick_stop_active);
  EXPECT_EQ(cia402::decode_statusword(0x021F), PowerState::fault_reaction_active);
  EXPECT_EQ(cia402::decode_statusword(0x0218), PowerState::fault);
  EXPECT_EQ(cia402::next_controlword(PowerState::switch_on_disabled), 0x0006);
  EXPECT_EQ(cia402::next_controlword(PowerState::ready_to_switch_on), 0x0007);
  EXPECT_EQ(cia402::next_controlword(PowerState::switched_on), 0x000F);

  cia402::SdoReply r;
  ASSERT_TRUE(cia402::decode_sdo_reply(compact("585#6017100000000000"), 5, r));
  EXPECT_EQ(r.kind, cia402::SdoReplyKind::download_ok);
  EXPECT_EQ(r.index, 0x1017);
  ASSERT_TRUE(cia402::decode_sdo_reply(compact("585#8060600000000206"), 5, r));
  EXPECT_EQ(r.kind, cia402::SdoReplyKind::abort);
  EXPECT_EQ(r.abort_code, 0x06020000U);  // object does not exist
  EXPECT_FALSE(cia402::decode_sdo_reply(compact("586#6017100000000000"), 5, r));
}

// The drive side's frames (the simulated drives) and the host's decoders of them, and the other
// way round: one layout, checked byte for byte against CiA 301/402.
TEST(Cia402, DriveSideFramesAndRoundTrips) {
  using cia402::PowerState;
  for (int s = 1; s <= 8; ++s) {
    const auto state = static_cast<PowerState>(s);
    EXPECT_EQ(cia402::decode_statusword(cia402::statusword_of(state)), state)
        << cia402::to_string(state);
  }
  // SDO: upload request (ccs=2), expedited upload reply (scs=2, size in the command byte),
  // download confirmation (scs=3), abort (0x80, code little-endian).
  EXPECT_EQ(to_string(cia402::sdo_upload(5, 0x1000, 0)), "605#4000100000000000");
  EXPECT_EQ(to_string(cia402::sdo_upload_reply(5, 0x1000, 0, 0x00020192, 4)),
            "585#4300100092010200");
  EXPECT_EQ(to_string(cia402::sdo_upload_reply(5, 0x6041, 0, 0x0237, 2)), "585#4B41600037020000");
  EXPECT_EQ(to_string(cia402::sdo_upload_reply(5, 0x6061, 0, 3, 1)), "585#4F61600003000000");
  EXPECT_EQ(to_string(cia402::sdo_download_reply(5, 0x1017, 0)), "585#6017100000000000");
  EXPECT_EQ(to_string(cia402::sdo_abort(5, 0x2345, 1, 0x06020000)), "585#8045230100000206");
  cia402::SdoReply r;
  ASSERT_TRUE(cia402::decode_sdo_reply(cia402::sdo_upload_reply(5, 0x6041, 0, 0x0237, 2), 5, r));
  EXPECT_EQ(r.kind, cia402::SdoReplyKind::upload_ok);
  EXPECT_EQ(r.value, 0x0237U);
  EXPECT_EQ(r.size, 2);
  ASSERT_TRUE(cia402::decode_sdo_reply(cia402::sdo_abort(5, 0x2345, 1, 0x06090011), 5, r));
  EXPECT_EQ(r.kind, cia402::SdoReplyKind::abort);
  EXPECT_EQ(r.abort_code, 0x06090011U);
  EXPECT_EQ(r.sub, 1);
  cia402::SdoRequest q;
  ASSERT_TRUE(cia402::decode_sdo_request(cia402::sdo_download(5, 0x1017, 0, 100, 2), 5, q));
  EXPECT_EQ(q.kind, cia402::SdoRequestKind::download);
  EXPECT_TRUE(q.expedited);
  EXPECT_EQ(q.size, 2);
  EXPECT_EQ(q.value, 100U);
  EXPECT_EQ(q.index, 0x1017);
  ASSERT_TRUE(cia402::decode_sdo_request(cia402::sdo_upload(5, 0x606C, 0), 5, q));
  EXPECT_EQ(q.kind, cia402::SdoRequestKind::upload);
  EXPECT_EQ(q.index, 0x606C);
  EXPECT_FALSE(cia402::decode_sdo_request(cia402::sdo_upload(6, 0x606C, 0), 5, q)) << "node 6";
  for (const cia402::SdoWrite& w : cia402::setup_writes(7, {})) {
    ASSERT_TRUE(
        cia402::decode_sdo_request(cia402::sdo_download(7, w.index, w.sub, w.value, w.size), 7, q));
    EXPECT_EQ(q.value, w.value);
    EXPECT_EQ(q.size, w.size);
  }
  // PDOs, EMCY, heartbeat, NMT.
  EXPECT_EQ(to_string(cia402::tpdo1(5, 0x0237)), "185#3702");
  EXPECT_EQ(to_string(cia402::tpdo2(5, -1, 600)), "285#FFFFFFFF58020000");
  EXPECT_EQ(to_string(cia402::emcy(5, 0x8250, 0x10)), "085#5082100000000000");
  std::uint16_t word = 0;
  std::int32_t a = 0, b = 0;
  ASSERT_TRUE(cia402::decode_tpdo1(cia402::tpdo1(5, 0x0218), 5, word));
  EXPECT_EQ(word, 0x0218);
  ASSERT_TRUE(cia402::decode_tpdo2(cia402::tpdo2(5, -123456, 789), 5, a, b));
  EXPECT_EQ(a, -123456);
  EXPECT_EQ(b, 789);
  ASSERT_TRUE(cia402::decode_rpdo1(cia402::rpdo1(5, 0x000F, -1000), 5, word, a));
  EXPECT_EQ(word, 0x000F);
  EXPECT_EQ(a, -1000);
  EXPECT_FALSE(cia402::decode_rpdo1(cia402::rpdo1(5, 0x000F, -1000), 4, word, a));
  ASSERT_TRUE(cia402::decode_emcy(cia402::emcy(5, 0x8250, 0x10), 5, word));
  EXPECT_EQ(word, 0x8250);
  cia402::NmtState hb{};
  ASSERT_TRUE(cia402::decode_heartbeat(cia402::heartbeat(5, cia402::NmtState::operational), 5, hb));
  EXPECT_EQ(hb, cia402::NmtState::operational);
  cia402::NmtCommand cmd{};
  int target = -1;
  ASSERT_TRUE(cia402::decode_nmt(cia402::nmt(cia402::NmtCommand::reset_node, 0), cmd, target));
  EXPECT_EQ(cmd, cia402::NmtCommand::reset_node);
  EXPECT_EQ(target, 0);
}

TEST(Slcan, EncodesEveryFrameKind) {
  char buf[32];
  std::size_t n = encode_slcan_frame(make_frame(0x02D, {0, 0, 0x20, 0x40, 0, 0, 0, 0}), buf);
  EXPECT_EQ(std::string(buf, n), "t02D80000204000000000\r");
  n = encode_slcan_frame(make_frame(0x12345678, {0xAB, 0xCD}, true), buf);
  EXPECT_EQ(std::string(buf, n), "T123456782ABCD\r");
  CanFrame r = make_frame(0x029, {});
  r.rtr = true;
  r.dlc = 8;
  n = encode_slcan_frame(r, buf);
  EXPECT_EQ(std::string(buf, n), "r0298\r");
  r.extended = true;
  n = encode_slcan_frame(r, buf);
  EXPECT_EQ(std::string(buf, n), "R000000298\r");
  EXPECT_EQ(encode_slcan_frame(make_frame(0x800, {}), buf), 0U);
  EXPECT_EQ(slcan_bitrate_code(250000), 5);
  EXPECT_EQ(slcan_bitrate_code(1000000), 8);
  EXPECT_EQ(slcan_bitrate_code(333333), -1);
}

TEST(Slcan, RoundTripsRandomFrames) {
  std::mt19937 rng(8);
  for (const CanFrame& f : random_frames(rng, 2000)) {
    char buf[32];
    const std::size_t n = encode_slcan_frame(f, buf);
    ASSERT_GT(n, 0U);
    ASSERT_EQ(buf[n - 1], '\r');
    const SlcanMessage m = decode_slcan_line(std::string_view(buf, n - 1));
    ASSERT_EQ(m.kind, SlcanKind::frame) << m.reason;
    EXPECT_EQ(m.frame, f) << to_string(f);
  }
}

TEST(Slcan, DecodesAdapterDialects) {
  // Lowercase hex, an appended millisecond timestamp, bare acks, status, BELL.
  SlcanMessage m = decode_slcan_line("t02d2abcd");
  ASSERT_EQ(m.kind, SlcanKind::frame);
  EXPECT_EQ(m.frame, make_frame(0x02D, {0xAB, 0xCD}));
  EXPECT_FALSE(m.has_timestamp);
  m = decode_slcan_line("t02D2ABCD1F40");
  ASSERT_EQ(m.kind, SlcanKind::frame);
  EXPECT_TRUE(m.has_timestamp);
  EXPECT_EQ(m.timestamp_ms, 0x1F40);
  m = decode_slcan_line("r0298EA5F");
  ASSERT_EQ(m.kind, SlcanKind::frame);
  EXPECT_TRUE(m.frame.rtr);
  EXPECT_EQ(m.frame.dlc, 8);
  EXPECT_EQ(decode_slcan_line("").kind, SlcanKind::ack);
  EXPECT_EQ(decode_slcan_line("z").kind, SlcanKind::ack);
  EXPECT_EQ(decode_slcan_line("Z").kind, SlcanKind::ack);
  EXPECT_EQ(decode_slcan_line("\a").kind, SlcanKind::error);
  m = decode_slcan_line("F24");
  ASSERT_EQ(m.kind, SlcanKind::status);
  EXPECT_EQ(m.status, SlcanStatus::error_passive | SlcanStatus::error_warning);
  EXPECT_EQ(decode_slcan_line("V1013").kind, SlcanKind::other);

  // Line splitting: CR, LF, CR LF, BELL inside a stream, a line split across reads.
  std::vector<std::string> lines;
  SlcanLineSplitter split;
  const auto collect = [&](std::string_view l, bool too_long) {
    lines.push_back(too_long ? std::string("<long>") : std::string(l));
  };
  const std::string stream = "t1231AA\rt1231BB\nt1231CC\r\n\r\a";
  split.feed(stream.data(), 5, collect);
  split.feed(stream.data() + 5, stream.size() - 5, collect);
  ASSERT_EQ(lines.size(), 5U);
  EXPECT_EQ(lines[0], "t1231AA");
  EXPECT_EQ(lines[1], "t1231BB");
  EXPECT_EQ(lines[2], "t1231CC");
  EXPECT_EQ(lines[3], "");  // the bare CR: an ack
  EXPECT_EQ(lines[4], "\a");
  lines.clear();
  const std::string long_line(100, '1');
  split.feed(long_line.data(), long_line.size(), collect);
  split.feed("\rt1230\r", 7, collect);
  ASSERT_EQ(lines.size(), 2U);
  EXPECT_EQ(lines[0], "<long>");
  EXPECT_EQ(lines[1], "t1230");
}

TEST(Slcan, RejectsMalformedLines) {
  for (const char* bad :
       {"t12", "t1239", "t12G1AA", "t8001AA", "t1232AA", "t1231AAB", "t1231AA12345", "T1234567",
        "T2000000011", "Fx1", "F1", "Q", "t1231ZZ", "t1231AA1G00"}) {
    const SlcanMessage m = decode_slcan_line(bad);
    EXPECT_EQ(m.kind, SlcanKind::malformed) << bad;
    EXPECT_STRNE(m.reason, "") << bad;
  }
}

TEST(Cannelloni, EncodesTheV2Layout) {
  const CanFrame frames[] = {make_frame(0x02D, {0, 0, 0x20, 0x40, 0, 0, 0, 0}),
                             make_frame(0x12345678, {0xAA}, true)};
  CanFrame rtr = make_frame(0x029, {});
  rtr.rtr = true;
  rtr.dlc = 8;
  std::array<std::uint8_t, 64> buf{};
  std::size_t n = encode_cannelloni(frames, 7, buf);
  const std::vector<std::uint8_t> expected = {2,    0,    7,    0,    2,  // header
                                              0x00, 0x00, 0x00, 0x2D, 8, 0,   0,
                                              0x20, 0x40, 0,    0,    0, 0,      // frame 1
                                              0x92, 0x34, 0x56, 0x78, 1, 0xAA};  // EFF flag set
  EXPECT_EQ(std::vector<std::uint8_t>(buf.begin(), buf.begin() + static_cast<long>(n)), expected);
  n = encode_cannelloni(std::span<const CanFrame>(&rtr, 1), 0, buf);
  // RTR: flag in can_id, len is the requested length, no data bytes.
  const std::vector<std::uint8_t> rtr_expected = {2, 0, 0, 0, 1, 0x40, 0x00, 0x00, 0x29, 8};
  EXPECT_EQ(std::vector<std::uint8_t>(buf.begin(), buf.begin() + static_cast<long>(n)),
            rtr_expected);
  std::array<std::uint8_t, 8> tiny{};
  EXPECT_EQ(encode_cannelloni(frames, 0, tiny), 0U);
}

TEST(Cannelloni, RoundTripsRandomBatches) {
  std::mt19937 rng(9);
  std::array<std::uint8_t, 1500> buf{};
  std::array<CanFrame, 128> decoded{};
  for (int round = 0; round < 300; ++round) {
    const auto frames = random_frames(rng, rng() % 60);
    const std::size_t n = encode_cannelloni(frames, static_cast<std::uint8_t>(round), buf);
    ASSERT_GT(n, 0U);
    const CannelloniDecoded d = decode_cannelloni(std::span(buf.data(), n), decoded);
    ASSERT_EQ(d.status, CannelloniStatus::ok) << to_string(d.status);
    ASSERT_EQ(d.frame_count, frames.size());
    EXPECT_EQ(d.sequence, static_cast<std::uint8_t>(round));
    for (std::size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(decoded[i], frames[i]);
  }
}

TEST(Cannelloni, RejectsMalformedDatagramsWithReasons) {
  std::array<CanFrame, 4> out{};
  const auto decode = [&](std::vector<std::uint8_t> d) {
    return decode_cannelloni(std::span<const std::uint8_t>(d), out).status;
  };
  EXPECT_EQ(decode({2, 0, 0, 0}), CannelloniStatus::too_short);
  EXPECT_EQ(decode({1, 0, 0, 0, 0}), CannelloniStatus::bad_version);
  EXPECT_EQ(decode({2, 1, 0, 0, 0}), CannelloniStatus::bad_op_code);
  EXPECT_EQ(decode({2, 0, 0, 0, 1, 0, 0, 1}), CannelloniStatus::truncated_header);
  EXPECT_EQ(decode({2, 0, 0, 0, 1, 0, 0, 1, 0x23, 4, 1, 2}), CannelloniStatus::truncated_data);
  EXPECT_EQ(decode({2, 0, 0, 0, 1, 0, 0, 1, 0x23, 9, 1, 2, 3, 4, 5, 6, 7, 8, 9}),
            CannelloniStatus::bad_length);
  EXPECT_EQ(decode({2, 0, 0, 0, 1, 0, 0, 1, 0x23, 0x82, 0, 1, 2}),
            CannelloniStatus::fd_unsupported);
  EXPECT_EQ(decode({2, 0, 0, 0, 1, 0, 0, 1, 0x23, 1, 1, 0xFF}), CannelloniStatus::trailing_bytes);
  EXPECT_EQ(decode({2, 0, 0, 0,    5, 0, 0, 1, 0x23, 0, 0, 0, 1, 0x23, 0,
                    0, 0, 1, 0x23, 0, 0, 0, 1, 0x23, 0, 0, 0, 1, 0x23, 0}),
            CannelloniStatus::too_many_frames);
  EXPECT_EQ(decode({2, 0, 0, 0, 0}), CannelloniStatus::ok);  // empty: harmless
  // An error frame is counted, not returned as data.
  const std::vector<std::uint8_t> err = {2, 0, 0, 0, 1, 0x20, 0, 0, 0x40,
                                         8, 0, 0, 0, 0, 0,    0, 0, 0};
  const CannelloniDecoded d = decode_cannelloni(std::span<const std::uint8_t>(err), out);
  EXPECT_EQ(d.status, CannelloniStatus::ok);
  EXPECT_EQ(d.frame_count, 0U);
  EXPECT_EQ(d.error_frame_count, 1U);
  EXPECT_EQ(d.last_error_class, 0x40U);  // CAN_ERR_BUSOFF
}

TEST(CandumpLog, FormatsAndParsesLines) {
  char line[96];
  const std::size_t n =
      LogWriter::format_line(1436509052249713, "can0", odrive::set_input_vel(1, 2.5f), line);
  EXPECT_EQ(std::string(line, n), "(1436509052.249713) can0 02D#0000204000000000\n");
  LogRecord r;
  const char* reason = "";
  ASSERT_TRUE(parse_candump_line("(1436509052.000001) vcan0 12345678#R", r, &reason)) << reason;
  EXPECT_EQ(r.wall_us, 1436509052000001);
  EXPECT_EQ(r.interface, "vcan0");
  EXPECT_TRUE(r.frame.extended);
  EXPECT_TRUE(r.frame.rtr);
  ASSERT_TRUE(parse_candump_line("(0000000001.500000) can0 029#R8 R", r, &reason)) << reason;
  EXPECT_EQ(r.frame.dlc, 8);
  for (const char* bad :
       {"1436509052.249713 can0 02D#00", "(1436509052.2497) can0 02D#00", "(1436509052.249713)",
        "(1436509052.249713) can0", "(1436509052.249713) can0 02D#0",
        "(1436509052.249713) can0 02D##100", "(1436509052.249713) can0 02D#00 extra"}) {
    EXPECT_FALSE(parse_candump_line(bad, r, &reason)) << bad;
  }
}

TEST(BusSpec, ParsesEveryForm) {
  BusSpec s = parse_bus_spec("socketcan:can0");
  EXPECT_EQ(s.kind, BusKind::socketcan);
  EXPECT_EQ(s.socketcan.interface, "can0");
  s = parse_bus_spec("slcan:/dev/ttyACM0");
  EXPECT_EQ(s.kind, BusKind::slcan);
  EXPECT_EQ(s.slcan.tty, "/dev/ttyACM0");
  EXPECT_EQ(s.slcan.tty_baud, 115200U);
  EXPECT_EQ(s.slcan.bitrate, 250000U);
  s = parse_bus_spec("slcan:/dev/ttyUSB1@921600,bitrate=1000000");
  EXPECT_EQ(s.slcan.tty, "/dev/ttyUSB1");
  EXPECT_EQ(s.slcan.tty_baud, 921600U);
  EXPECT_EQ(s.slcan.bitrate, 1000000U);
  s = parse_bus_spec("udp:127.0.0.1:20000");
  EXPECT_EQ(s.kind, BusKind::udp);
  EXPECT_EQ(s.udp.remote_host, "127.0.0.1");
  EXPECT_EQ(s.udp.remote_port, 20000);
  EXPECT_EQ(s.udp.local_port, 20000);
  s = parse_bus_spec("udp:robot.local:20000:20001");
  EXPECT_EQ(s.udp.remote_host, "robot.local");
  EXPECT_EQ(s.udp.local_port, 20001);
  s = parse_bus_spec("log:run.log");
  EXPECT_EQ(s.kind, BusKind::log);
  EXPECT_EQ(s.log.path, "run.log");
  EXPECT_EQ(parse_bus_spec("sim").kind, BusKind::sim);
}

TEST(BusSpec, RejectsBadSpecsClearly) {
  const auto message = [](const char* spec) {
    try {
      parse_bus_spec(spec);
    } catch (const nav::Error& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(message("can0"),
            "bad bus 'can0': expected socketcan:IFACE, slcan:TTY[@BAUD][,bitrate=N], "
            "udp:HOST:PORT[:LOCALPORT], log:FILE or sim");
  EXPECT_EQ(message("socketcan:"),
            "bad bus 'socketcan:': missing interface name, e.g. socketcan:can0");
  EXPECT_EQ(
      message("udp:127.0.0.1"),
      "bad bus 'udp:127.0.0.1': expected udp:HOST:PORT[:LOCALPORT], e.g. udp:127.0.0.1:20000");
  EXPECT_EQ(message("udp:127.0.0.1:70000"),
            "bad bus 'udp:127.0.0.1:70000': port must be a whole number 1..65535, got '70000'");
  EXPECT_EQ(message("slcan:/dev/ttyACM0,bitrate=300000"),
            "bad bus 'slcan:/dev/ttyACM0,bitrate=300000': bitrate must be one of 10000, 20000, "
            "50000, 100000, 125000, 250000, 500000, 800000, 1000000");
  EXPECT_EQ(message("slcan:/dev/ttyACM0,speed=1"),
            "bad bus 'slcan:/dev/ttyACM0,speed=1': unknown slcan option 'speed=1': expected "
            "bitrate=N");
  EXPECT_EQ(message("vcan:x"),
            "bad bus 'vcan:x': unknown bus type 'vcan'; expected socketcan:IFACE, "
            "slcan:TTY[@BAUD][,bitrate=N], udp:HOST:PORT[:LOCALPORT], log:FILE or sim");
  EXPECT_EQ(message("log:"), "bad bus 'log:': missing file, e.g. log:run.log");
}
