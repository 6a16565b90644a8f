// nav::sensing: the UDP JSON codec and receiver, the sensors file, the CAN sensor frames.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "nav/can/frame.hpp"
#include "nav/can/loopback.hpp"
#include "nav/core/error.hpp"
#include "nav/sensing/can_codec.hpp"
#include "nav/sensing/convert.hpp"
#include "nav/sensing/json_codec.hpp"
#include "nav/sensing/sensor_tap_bus.hpp"
#include "nav/sensing/sensors_config.hpp"
#include "nav/sensing/udp.hpp"

#include "alloc_counter.hpp"

namespace {

using namespace nav::sensing;

JsonParseResult parse(const std::string& text, Message& m, double now = 100.0) {
  return parse_json_message(text.data(), text.size(), now, m);
}

TEST(SensorJson, ParsesAPose) {
  Message m;
  ASSERT_TRUE(parse(R"({"type":"pose","t":12.5,"x":1500,"y":1000.25,"theta":-0.5,)"
                    R"("sigma_xy":5,"sigma_theta":0.01})",
                    m)
                  .ok());
  ASSERT_EQ(m.kind, MessageKind::pose);
  EXPECT_EQ(m.pose.t_s, 12.5);
  EXPECT_EQ(m.pose.x_mm, 1500.0);
  EXPECT_EQ(m.pose.y_mm, 1000.25);
  EXPECT_TRUE(m.pose.has_theta);
  EXPECT_EQ(m.pose.theta_rad, -0.5);
  EXPECT_EQ(m.pose.sigma_xy_mm, 5.0);
  EXPECT_EQ(m.pose.sigma_theta_rad, 0.01);
  // Without θ, with an age instead of a time, with spaces and keys in any order.
  ASSERT_TRUE(parse(" { \"sigma_xy\" : 2e1 ,\"age\":0.05, \"y\":-3, \"x\":4, \"type\":\"pose\"}\n",
                    m, 100.0)
                  .ok());
  EXPECT_FALSE(m.pose.has_theta);
  EXPECT_NEAR(m.pose.t_s, 99.95, 1e-12);
  EXPECT_EQ(m.pose.sigma_xy_mm, 20.0);
}

TEST(SensorJson, ParsesRobots) {
  Message m;
  ASSERT_TRUE(parse(R"({"type":"robots","t":3,"robots":[{"id":1,"x":2200,"y":900,"radius":160,)"
                    R"("vx":300,"vy":-20},{"x":500,"y":500,"radius":150}]})",
                    m)
                  .ok());
  ASSERT_EQ(m.kind, MessageKind::robots);
  EXPECT_EQ(m.robots.t_s, 3.0);
  ASSERT_EQ(m.robots.count, 2u);
  EXPECT_EQ(m.robots.robots[0].id, 1);
  EXPECT_TRUE(m.robots.robots[0].has_velocity);
  EXPECT_EQ(m.robots.robots[0].vy_mm_s, -20.0);
  EXPECT_EQ(m.robots.robots[1].id, -1);
  EXPECT_FALSE(m.robots.robots[1].has_velocity);
  std::array<nav::estimate::Detection, kMaxRobots> d{};
  ASSERT_EQ(to_detections(m.robots, d), 2u);
  EXPECT_EQ(d[0].radius_mm, 160.0);
  // Nobody seen is a valid report.
  ASSERT_TRUE(parse(R"({"type":"robots","age":0,"robots":[]})", m).ok());
  EXPECT_EQ(m.robots.count, 0u);
}

struct BadCase {
  const char* text;
  JsonError error;
  std::size_t offset;
};

TEST(SensorJson, MalformedMessagesSayWhyAndWhere) {
  const BadCase cases[] = {
      {"", JsonError::syntax, 0},
      {"[1]", JsonError::not_an_object, 0},
      {R"({"type":"pose","t":1,"x":1,"y":2,"sigma_xy":5,"z":1})", JsonError::unknown_key, 46},
      {R"({"type":"pose","t":1,"x":1,"x":1,"y":2,"sigma_xy":5})", JsonError::duplicate_key, 27},
      {R"({"type":"pose","t":1,"x":1,"sigma_xy":5})", JsonError::missing_key, 0},
      {R"({"type":"pose","t":1,"x":"1","y":2,"sigma_xy":5})", JsonError::wrong_type, 25},
      {R"({"type":"pose","t":1,"x":1,"y":2,"sigma_xy":0})", JsonError::bad_value, 44},
      {R"({"type":"pose","t":1,"x":1e999,"y":2,"sigma_xy":1})", JsonError::bad_value, 25},
      {R"({"type":"pose","t":1,"x":1,"y":2,"sigma_xy":1,"theta":0})", JsonError::missing_key, 0},
      {R"({"type":"lidar","t":1})", JsonError::unknown_type, 8},
      {R"({"type":"pose","x":1,"y":2,"sigma_xy":1})", JsonError::both_times, 0},
      {R"({"type":"pose","t":1,"age":1,"x":1,"y":2,"sigma_xy":1})", JsonError::both_times, 21},
      {R"({"type":"pose","t":1,"x":1,"y":2,"sigma_xy":1} x)", JsonError::trailing_data, 47},
      {R"({"type":"pose","t":1,"x":01,"y":2,"sigma_xy":1})", JsonError::syntax, 26},
      {R"({"type":"pose","t":1,"x":NaN,"y":2,"sigma_xy":1})", JsonError::syntax, 25},
      {R"({"type":"pose","t":1,"x":1,"y":2,"sigma_xy":1)", JsonError::syntax, 45},
      {R"({"type":"robots","t":1,"x":1,"robots":[]})", JsonError::unknown_key, 23},
      {R"({"type":"robots","t":1,"robots":[{"x":1,"y":1}]})", JsonError::missing_key, 33},
      {R"({"type":"robots","t":1,"robots":[{"x":1,"y":1,"radius":5,"vx":1}]})",
       JsonError::missing_key, 33},
      {R"({"type":"robots","t":1,"robots":[{"id":1.5,"x":1,"y":1,"radius":5}]})",
       JsonError::bad_value, 39},
      {R"({"type":"robots","t":1,"robots":[1]})", JsonError::wrong_type, 33},
      {R"({"type":"robots","t":1,"robots":{}})", JsonError::wrong_type, 32},
      {R"({"type":"robots","t":1,"robots":[{"x":1,"y":1,"radius":5},{"x":1,"y":1,"radius":5},)"
       R"({"x":1,"y":1,"radius":5},{"x":1,"y":1,"radius":5},{"x":1,"y":1,"radius":5}]})",
       JsonError::too_many_robots, 133},
      {R"({"type":"robots","age":-1,"robots":[]})", JsonError::bad_value, 23},
      {"{\"type\":\"po\nse\"}", JsonError::syntax, 11},
  };
  for (const BadCase& c : cases) {
    Message m;
    const JsonParseResult r = parse(c.text, m);
    EXPECT_EQ(r.error, c.error) << c.text << ": " << to_string(r.error);
    EXPECT_EQ(r.offset, c.offset) << c.text;
  }
}

TEST(SensorJson, FormatRoundTrips) {
  Message m;
  m.kind = MessageKind::pose;
  m.pose = {12.345678901, 1500.125, -3.5, true, 3.0, 5.0, 0.0087};
  char buf[kMaxDatagram];
  std::size_t n = format_json_message(m, buf, sizeof buf);
  ASSERT_GT(n, 0u);
  Message back;
  ASSERT_TRUE(parse_json_message(buf, n, 0.0, back).ok()) << std::string(buf, n);
  EXPECT_EQ(back.pose.t_s, m.pose.t_s);  // shortest round-trip digits: exact
  EXPECT_EQ(back.pose.x_mm, m.pose.x_mm);
  EXPECT_EQ(back.pose.sigma_theta_rad, m.pose.sigma_theta_rad);
  m.kind = MessageKind::robots;
  m.robots.t_s = 7.25;
  m.robots.count = 4;
  for (std::size_t i = 0; i < 4; ++i) {
    m.robots.robots[i] = {static_cast<int>(i) - 1,
                          100.0 * static_cast<double>(i),
                          200.0,
                          150.0,
                          i % 2 == 0,
                          1.5,
                          -2.5};
  }
  n = format_json_message(m, buf, sizeof buf);
  ASSERT_TRUE(parse_json_message(buf, n, 0.0, back).ok()) << std::string(buf, n);
  ASSERT_EQ(back.robots.count, 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(back.robots.robots[i].id, m.robots.robots[i].id);
    EXPECT_EQ(back.robots.robots[i].has_velocity, m.robots.robots[i].has_velocity);
    EXPECT_EQ(back.robots.robots[i].x_mm, m.robots.robots[i].x_mm);
  }
  EXPECT_EQ(format_json_message(m, buf, 20), 0u);  // too small: nothing
}

TEST(SensorUdp, DrainsAtMostNPerCallAndCountsMalformed) {
  UdpReceiver rx(0);
  ASSERT_GT(rx.port(), 0);
  ASSERT_GE(rx.fd(), 0);
  UdpSender tx(rx.port());
  Message m;
  m.kind = MessageKind::pose;
  m.pose = {1.0, 10.0, 20.0, false, 0.0, 5.0, 0.0};
  for (int i = 0; i < 5; ++i) {
    m.pose.x_mm = i;
    ASSERT_TRUE(tx.send(m));
  }
  ASSERT_TRUE(tx.send_bytes("{oops", 5));
  const std::string big(kMaxDatagram + 10, ' ');
  ASSERT_TRUE(tx.send_bytes(big.data(), big.size()));
  std::array<Message, 3> out{};
  std::size_t n = rx.drain(out, 2.0);
  ASSERT_EQ(n, 3u);
  EXPECT_EQ(out[2].pose.x_mm, 2.0);
  n = rx.drain(out, 2.0);  // two more good, one malformed
  ASSERT_EQ(n, 2u);
  EXPECT_EQ(out[1].pose.x_mm, 4.0);
  n = rx.drain(out, 2.0);  // the oversized one
  EXPECT_EQ(n, 0u);
  EXPECT_EQ(rx.drain(out, 2.0), 0u);  // nothing left: does not block
  EXPECT_EQ(rx.stats().datagrams, 7u);
  EXPECT_EQ(rx.stats().messages, 5u);
  EXPECT_EQ(rx.stats().malformed, 2u);
  EXPECT_EQ(rx.stats().first_error.error, JsonError::syntax);
  EXPECT_EQ(rx.stats().last_error.error, JsonError::too_long);
}

TEST(SensorUdp, BindFailureIsAnError) {
  UdpReceiver a(0);
  EXPECT_THROW(UdpReceiver(a.port()), nav::Error);
  EXPECT_THROW(UdpReceiver(70000), nav::Error);
  EXPECT_THROW(UdpReceiver(0, "not-an-ip"), nav::Error);
}

constexpr const char* kSensors = R"(format: tablenav-sensors/1
udp: {port: 5800, max_datagrams_per_cycle: 8}
can:
  pose:
    id: 0x310
    x: {offset_bits: 0, bits: 16, type: signed, scale: 0.1}
    y: {offset_bits: 16, bits: 16, type: signed, scale: 0.1}
    theta: {offset_bits: 32, bits: 16, type: signed, scale: 0.0001}
    sigma_xy: {offset_bits: 48, bits: 8, type: unsigned, scale: 0.25}
    age: {offset_bits: 56, bits: 8, type: unsigned, scale: 0.001}
    sigma_theta_rad: 0.01
  robots:
    - id: 0x320
      x: {offset_bits: 0, bits: 16, type: signed}
      y: {offset_bits: 16, bits: 16, type: signed}
      vx: {offset_bits: 32, bits: 12, type: signed, scale: 2}
      vy: {offset_bits: 44, bits: 12, type: signed, scale: 2}
      valid: {offset_bits: 56, bits: 1, type: unsigned}
      radius_mm: 150
      robot_id: 1
      latency_s: 0.03
    - id: 0x18FF0321
      dlc: 6
      x: {offset_bits: 0, bits: 16, type: signed, endian: big}
      y: {offset_bits: 16, bits: 16, type: signed, endian: big}
      radius: {offset_bits: 32, bits: 8, type: unsigned, scale: 2}
      robot_id: {offset_bits: 40, bits: 8, type: unsigned}
pose_filter: {wheel_variance_mm2_per_mm: 0.02, gate_probability: 0.999, initial_sigma_theta_deg: 2}
tracker: {stale_s: 0.4, drop_s: 1.5, max_speed_mm_s: 1200, manoeuvre_chi2: 13.82,
          manoeuvre_sigma_velocity_mm_s: 300}
)";

TEST(SensorsConfig, LoadsTheExample) {
  const SensorsConfig c = load_sensors_config_string(kSensors, "sensors.yaml");
  EXPECT_TRUE(c.udp.enabled);
  EXPECT_EQ(c.udp.port, 5800);
  EXPECT_EQ(c.udp.host, "127.0.0.1");
  EXPECT_EQ(c.udp.max_datagrams_per_cycle, 8);
  EXPECT_TRUE(c.can_pose.present);
  EXPECT_EQ(c.can_pose.id, 0x310u);
  EXPECT_TRUE(c.can_pose.theta.present);
  EXPECT_EQ(c.can_pose.sigma_theta_rad, 0.01);
  ASSERT_EQ(c.can_robot_count, 2u);
  EXPECT_EQ(c.can_robots[0].radius_mm, 150.0);
  EXPECT_EQ(c.can_robots[0].robot_id_constant, 1);
  EXPECT_TRUE(c.can_robots[1].extended);
  EXPECT_TRUE(c.can_robots[1].x.big_endian);
  EXPECT_TRUE(c.can_robots[1].robot_id.present);
  EXPECT_EQ(c.pose_filter.wheel_variance_mm2_per_mm, 0.02);
  EXPECT_NEAR(c.pose_filter.initial_sigma_theta_rad, 2.0 * M_PI / 180.0, 1e-15);
  EXPECT_EQ(c.tracker.stale_s, 0.4);
  EXPECT_EQ(c.tracker.max_speed_mm_s, 1200.0);
  EXPECT_EQ(c.tracker.manoeuvre_chi2, 13.82);
  EXPECT_EQ(c.tracker.manoeuvre_sigma_velocity_mm_s, 300.0);
}

TEST(SensorsConfig, TheShippedExamplesLoad) {
  const SensorsConfig udp =
      load_sensors_config_file(std::string(NAV_SOURCE_DIR) + "/config/sensors-udp.yaml");
  EXPECT_TRUE(udp.udp.enabled);
  EXPECT_EQ(udp.udp.port, 5800);
  EXPECT_EQ(udp.tracker.stale_s, 0.5);
  const SensorsConfig can =
      load_sensors_config_file(std::string(NAV_SOURCE_DIR) + "/config/sensors-can.yaml");
  EXPECT_TRUE(can.can_pose.present);
  EXPECT_EQ(can.can_robot_count, 2u);
  EXPECT_FALSE(can.udp.enabled);
}

std::string error_of(const std::string& yaml) {
  try {
    load_sensors_config_string(yaml, "s.yaml");
  } catch (const nav::Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SensorsConfig, ErrorsNameTheFileLineAndColumn) {
  EXPECT_EQ(error_of(""),
            "s.yaml:1:1: error: empty sensors file: expected format: tablenav-sensors/1");
  EXPECT_EQ(error_of("format: tablenav-sensors/1\n"),
            "s.yaml:1:1: error: the sensors file gives no source: expected 'udp' and/or 'can'");
  EXPECT_NE(
      error_of("format: tablenav-sensors/1\nudp: {port: 0}\n").find("s.yaml:2:13: error: udp.port"),
      std::string::npos);
  EXPECT_NE(error_of("format: tablenav-sensors/1\nudp: {port: 1, colour: red}\n").find("s.yaml:2:"),
            std::string::npos);
  const std::string overlap = R"(format: tablenav-sensors/1
can:
  pose:
    id: 0x310
    x: {offset_bits: 0, bits: 16}
    y: {offset_bits: 8, bits: 16}
    sigma_xy_mm: 5
)";
  EXPECT_EQ(error_of(overlap), "s.yaml:4:5: error: can.pose: signals 'x' and 'y' overlap");
  const std::string no_sigma = R"(format: tablenav-sensors/1
can:
  pose:
    id: 0x310
    x: {offset_bits: 0, bits: 16}
    y: {offset_bits: 16, bits: 16}
)";
  EXPECT_EQ(error_of(no_sigma),
            "s.yaml:4:5: error: can.pose needs a 'sigma_xy' signal or a constant 'sigma_xy_mm'");
  const std::string beyond = R"(format: tablenav-sensors/1
can:
  robots:
    - id: 0x320
      dlc: 4
      x: {offset_bits: 0, bits: 16}
      y: {offset_bits: 16, bits: 24}
      radius_mm: 150
)";
  EXPECT_EQ(error_of(beyond),
            "s.yaml:7:10: error: can.robots[0].y: bits 16..39 do not fit in dlc 4");
  const std::string same_id = R"(format: tablenav-sensors/1
can:
  pose: {id: 0x310, x: {bits: 16}, y: {offset_bits: 16, bits: 16}, sigma_xy_mm: 5}
  robots:
    - {id: 0x310, x: {bits: 16}, y: {offset_bits: 16, bits: 16}, radius_mm: 150}
)";
  EXPECT_EQ(error_of(same_id),
            "s.yaml:5:7: error: can.robots[0] uses frame id 784 of another sensor frame");
  EXPECT_NE(error_of("format: tablenav-sensors/1\nudp: {port: 1}\ntracker: {stale_s: 3}\n")
                .find("tracker.drop_s must be larger than stale_s"),
            std::string::npos);
  EXPECT_NE(error_of("format: tablenav-sensors/2\nudp: {port: 1}\n").find("s.yaml:1:9:"),
            std::string::npos);
}

TEST(SensorCan, PoseRoundTripsThroughItsFrame) {
  const SensorsConfig c = load_sensors_config_string(kSensors, "sensors.yaml");
  CanSensorCodec codec(c);
  PoseMessage p{10.0, 1234.5, -321.7, true, 1.2345, 2.5, 0.0};
  nav::can::CanFrame f;
  ASSERT_TRUE(codec.encode_pose(p, 10.04, f));
  EXPECT_EQ(f.id, 0x310u);
  EXPECT_TRUE(codec.is_sensor_frame(f));
  Message m;
  ASSERT_EQ(codec.decode(f, m), CanDecodeStatus::message);
  ASSERT_EQ(m.kind, MessageKind::pose);
  EXPECT_NEAR(m.pose.x_mm, 1234.5, 0.05);
  EXPECT_NEAR(m.pose.y_mm, -321.7, 0.05);
  EXPECT_NEAR(m.pose.theta_rad, 1.2345, 5e-5);
  EXPECT_EQ(m.pose.sigma_xy_mm, 2.5);
  EXPECT_EQ(m.pose.sigma_theta_rad, 0.01);  // the constant
  EXPECT_NEAR(m.pose.t_s, 10.0, 1e-3);      // reception time minus the age signal
  // Little-endian bytes: x = 12345 (0x3039) in bytes 0-1.
  EXPECT_EQ(f.data[0], 0x39);
  EXPECT_EQ(f.data[1], 0x30);
}

TEST(SensorCan, RobotFramesDecodeToOneRobotEach) {
  const SensorsConfig c = load_sensors_config_string(kSensors, "sensors.yaml");
  CanSensorCodec codec(c);
  RobotReport r{7, 2000.0, 900.0, 180.0, true, 300.0, -100.0};
  nav::can::CanFrame f;
  ASSERT_TRUE(codec.encode_robot(0, r, 5.0, 5.0, f));
  Message m;
  ASSERT_EQ(codec.decode(f, m), CanDecodeStatus::message);
  ASSERT_EQ(m.kind, MessageKind::robots);
  ASSERT_EQ(m.robots.count, 1u);
  EXPECT_EQ(m.robots.robots[0].id, 1);  // the slot's constant id
  EXPECT_EQ(m.robots.robots[0].radius_mm, 150.0);
  EXPECT_EQ(m.robots.robots[0].vx_mm_s, 300.0);
  EXPECT_EQ(m.robots.robots[0].vy_mm_s, -100.0);
  EXPECT_NEAR(m.robots.t_s, 5.0 - 0.03, 1e-9);  // the constant latency
  // valid = 0: not seen.
  f.data[7] = 0;
  EXPECT_EQ(codec.decode(f, m), CanDecodeStatus::not_detected);
  // The big-endian, extended one.
  ASSERT_TRUE(codec.encode_robot(1, r, 5.0, 5.0, f));
  EXPECT_TRUE(f.extended);
  EXPECT_EQ(f.dlc, 6);
  EXPECT_EQ(f.data[0], 0x07);  // 2000 = 0x07D0, big-endian
  EXPECT_EQ(f.data[1], 0xD0);
  ASSERT_EQ(codec.decode(f, m), CanDecodeStatus::message);
  EXPECT_EQ(m.robots.robots[0].id, 7);
  EXPECT_EQ(m.robots.robots[0].radius_mm, 180.0);
  EXPECT_FALSE(m.robots.robots[0].has_velocity);
  EXPECT_EQ(codec.stats().messages, 2u);
  EXPECT_EQ(codec.stats().not_detected, 1u);
}

TEST(SensorCan, MalformedFramesAreCountedNotFatal) {
  const SensorsConfig c = load_sensors_config_string(kSensors, "sensors.yaml");
  CanSensorCodec codec(c);
  Message m;
  nav::can::CanFrame other = nav::can::make_frame(0x123, {1, 2, 3});
  EXPECT_FALSE(codec.is_sensor_frame(other));
  EXPECT_EQ(codec.decode(other, m), CanDecodeStatus::not_ours);
  nav::can::CanFrame short_pose = nav::can::make_frame(0x310, {1, 2, 3});
  EXPECT_EQ(codec.decode(short_pose, m), CanDecodeStatus::malformed);
  nav::can::CanFrame zero_sigma = nav::can::make_frame(0x310, {0, 0, 0, 0, 0, 0, 0, 0});
  EXPECT_EQ(codec.decode(zero_sigma, m), CanDecodeStatus::malformed);
  nav::can::CanFrame rtr = nav::can::make_frame(0x320, {});
  rtr.rtr = true;
  EXPECT_EQ(codec.decode(rtr, m), CanDecodeStatus::malformed);
  nav::can::CanFrame zero_radius = nav::can::make_frame(0x18FF0321, {0, 0, 0, 0, 0, 0}, true);
  EXPECT_EQ(codec.decode(zero_radius, m), CanDecodeStatus::malformed);
  EXPECT_EQ(codec.stats().malformed, 4u);
  EXPECT_EQ(codec.stats().first_error, CanDecodeError::too_short);
  EXPECT_EQ(codec.stats().last_error, CanDecodeError::bad_radius);
}

TEST(SensorTapBus, TakesSensorFramesOutAndPassesTheRest) {
  const SensorsConfig c = load_sensors_config_string(kSensors, "sensors.yaml");
  CanSensorCodec codec(c);
  auto [host, node] = nav::can::make_loopback_pair();
  SensorTapBus tap(*host, codec);
  EXPECT_EQ(tap.fd(), host->fd());
  nav::can::CanFrame pose, robot;
  codec.encode_pose({1.0, 100.0, 200.0, true, 0.1, 4.0, 0.0}, 1.0, pose);
  codec.encode_robot(0, {-1, 1500.0, 1000.0, 150.0, true, 10.0, 0.0}, 1.0, 1.0, robot);
  const nav::can::CanFrame drive = nav::can::make_frame(0x009, {1, 2, 3, 4});
  ASSERT_EQ(node->try_send(drive), nav::can::SendStatus::ok);
  ASSERT_EQ(node->try_send(pose), nav::can::SendStatus::ok);
  ASSERT_EQ(node->try_send(drive), nav::can::SendStatus::ok);
  ASSERT_EQ(node->try_send(robot), nav::can::SendStatus::ok);
  nav::can::RxBatch batch;
  tap.poll(nav::can::Duration{0}, batch);
  ASSERT_EQ(batch.frame_count, 2u);  // only the drive frames go on
  EXPECT_EQ(batch.frames[0].id, 0x009u);
  EXPECT_EQ(batch.frames[1].id, 0x009u);
  std::array<Message, 4> inbox{};
  ASSERT_EQ(tap.take(inbox), 2u);
  EXPECT_EQ(inbox[0].kind, MessageKind::pose);
  EXPECT_NEAR(inbox[0].pose.x_mm, 100.0, 0.05);
  EXPECT_EQ(inbox[1].kind, MessageKind::robots);
  EXPECT_EQ(tap.take(inbox), 0u);
  // A full inbox keeps the newest messages.
  for (int i = 0; i < static_cast<int>(SensorTapBus::kInbox) + 3; ++i) {
    codec.encode_pose({1.0, 10.0 * i, 200.0, true, 0.1, 4.0, 0.0}, 1.0, pose);
    ASSERT_EQ(node->try_send(pose), nav::can::SendStatus::ok);
    tap.poll(nav::can::Duration{0}, batch);
  }
  EXPECT_EQ(tap.overflowed(), 3u);
  std::array<Message, SensorTapBus::kInbox> all{};
  ASSERT_EQ(tap.take(all), SensorTapBus::kInbox);
  EXPECT_NEAR(all[0].pose.x_mm, 30.0, 0.05);
}

// What runs in the control cycle (receive, parse, decode, filter, track) allocates nothing.
TEST(SensingCycle, AllocatesNothing) {
  const SensorsConfig c = load_sensors_config_string(kSensors, "sensors.yaml");
  CanSensorCodec codec(c);
  UdpReceiver rx(0);
  UdpSender tx(rx.port());
  nav::estimate::PoseFilterParams fp;
  fp.wheel_base_mm = 300.0;
  auto filter = std::make_unique<nav::estimate::PoseFilter>(fp, nav::geometry::Pose{}, 0.0);
  nav::estimate::Tracker tracker(c.tracker);
  std::array<Message, 8> inbox{};
  std::array<nav::estimate::Detection, kMaxRobots> detections{};
  nav::can::CanFrame pose_frame, robot_frame;
  codec.encode_pose({0.0, 5.0, 0.0, true, 0.0, 4.0, 0.01}, 0.0, pose_frame);
  codec.encode_robot(0, {-1, 1500.0, 1000.0, 150.0, true, 100.0, 0.0}, 0.0, 0.0, robot_frame);
  g_allocations = 0;
  g_counting = true;
  ::operator delete(::operator new(16));  // the counter itself works (not elidable)
  g_counting = false;
  ASSERT_EQ(g_allocations.load(), 1);
  g_allocations = 0;
  g_counting = true;
  for (int k = 1; k <= 100; ++k) {
    const double t = 0.01 * k;
    Message out;
    out.kind = MessageKind::robots;
    out.robots.t_s = t - 0.05;
    out.robots.count = 1;
    out.robots.robots[0] = {2, 1500.0 + k, 1000.0, 150.0, false, 0.0, 0.0};
    tx.send(out);
    filter->predict({t, 5.0, 5.2});
    const std::size_t n = rx.drain(inbox, t);
    for (std::size_t i = 0; i < n; ++i) {
      tracker.update(inbox[i].robots.t_s,
                     {detections.data(), to_detections(inbox[i].robots, detections)});
    }
    Message m;
    pose_frame.time = nav::can::MonoTime(nav::can::from_seconds(t));
    if (k % 10 == 0 && codec.decode(pose_frame, m) == CanDecodeStatus::message) {
      m.pose.t_s = t - 0.05;  // late: a replay
      m.pose.x_mm = filter->pose().x_mm;
      filter->correct(to_measurement(m.pose));
    }
    codec.decode(robot_frame, m);
    (void)tracker.predict(t);
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_GE(filter->counters().replays, 5u);
  EXPECT_GE(tracker.counters().associated, 50u);
}

}  // namespace
