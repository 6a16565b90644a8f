// The navigation service (docs/service.md): the command codec against good and bad lines, the
// link's queues, and the run loop in service mode driven by a scripted strategy cycle by cycle
// (deterministic, simulated time): goals, a shape change while moving, refusals, cancel, the
// match clock's start and end, the emergency stop, set_pose; no cycle allocates.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <memory>
#include <numbers>
#include <sstream>
#include <vector>

#include "nav/can/loopback.hpp"
#include "nav/map/build.hpp"
#include "nav/map/load.hpp"
#include "nav/planning/artefacts.hpp"
#include "nav/run/match_signals.hpp"
#include "nav/run/runner.hpp"
#include "nav/run/shapes.hpp"
#include "nav/run/simulated.hpp"
#include "nav/service/protocol.hpp"
#include "nav/service/server.hpp"
#include "nav/sim/model_drives.hpp"
#include "nav/sim/robot_model.hpp"
#include "nav/trajectory/log.hpp"

#include "alloc_counter.hpp"
#include "planned_bundle.hpp"

namespace {

using namespace nav;
using geometry::Pose;
using service::CommandKind;
using service::parse_command;

// --- the codec ---

TEST(ServiceProtocol, ParsesEveryCommand) {
  auto c = parse_command(R"({"cmd": "goto", "id": 7, "goal": [2600, 500, 180]})");
  ASSERT_TRUE(c.command) << c.error;
  EXPECT_EQ(c.command->kind, CommandKind::go);
  EXPECT_EQ(c.command->id, 7);
  EXPECT_DOUBLE_EQ(c.command->goal.position.x, 2600);
  ASSERT_TRUE(c.command->goal.heading_rad);
  EXPECT_NEAR(*c.command->goal.heading_rad, std::numbers::pi, 1e-12);

  c = parse_command(R"({"cmd":"goto","id":8,"goal":"target","shape":"arm_open","no_reverse":true,)"
                    R"("ranking":"gdwa-rhc","tolerance_mm":15,"time_limit_s":20})");
  ASSERT_TRUE(c.command) << c.error;
  EXPECT_EQ(c.command->goal.name, "target");
  EXPECT_EQ(*c.command->shape, "arm_open");
  EXPECT_TRUE(c.command->no_reverse);
  EXPECT_EQ(*c.command->ranking, dwa::Ranking::gdwa_rhc);
  EXPECT_DOUBLE_EQ(*c.command->tolerance_mm, 15);
  EXPECT_DOUBLE_EQ(*c.command->time_limit_s, 20);

  c = parse_command(R"({"cmd":"goto","id":9,"goal":[100.5, 200]})");
  ASSERT_TRUE(c.command);
  EXPECT_FALSE(c.command->goal.heading_rad);

  for (const char* simple : {"hello", "status", "stop", "start", "estop"}) {
    c = parse_command(std::string(R"({"cmd":")") + simple + R"(","id":1})");
    ASSERT_TRUE(c.command) << simple << ": " << c.error;
    EXPECT_EQ(std::string(service::to_string(c.command->kind)), simple);
  }
  c = parse_command(R"({"cmd":"cancel","id":3,"goal_id":7})");
  ASSERT_TRUE(c.command);
  EXPECT_EQ(*c.command->goal_id, 7);
  c = parse_command(R"({"cmd":"cancel","id":3})");
  ASSERT_TRUE(c.command);
  EXPECT_FALSE(c.command->goal_id);
  c = parse_command(R"({"cmd":"set_shape","id":4,"shape":"arm_open"})");
  ASSERT_TRUE(c.command);
  EXPECT_EQ(*c.command->shape, "arm_open");
  c = parse_command(R"({"cmd":"set_pose","id":5,"pose":[300,1000,90]})");
  ASSERT_TRUE(c.command);
  EXPECT_NEAR(c.command->pose.theta_rad, std::numbers::pi / 2, 1e-12);
  c = parse_command(R"({"cmd":"side","id":6,"side":"B"})");
  ASSERT_TRUE(c.command);
  EXPECT_EQ(c.command->side, 'B');
}

TEST(ServiceProtocol, RejectsBadLinesWithAReason) {
  struct Case {
    const char* line;
    const char* reason;  // a part of the error
    bool has_id;
  };
  const Case cases[] = {
      {"not json", "not JSON", false},
      {"", "not JSON", false},
      {"[1, 2]", "JSON object", false},
      {R"({"cmd":"goto"})", "'id'", false},
      {R"({"cmd":"goto","id":"seven","goal":"target"})", "'id' must be an integer", false},
      {R"({"cmd":"goto","id":1.5,"goal":"target"})", "'id' must be an integer", false},
      {R"({"id":1})", "string 'cmd'", true},
      {R"({"cmd":42,"id":1})", "string 'cmd'", true},
      {R"({"cmd":"fly","id":1})", "unknown command 'fly'", true},
      {R"({"cmd":"goto","id":1})", "goto needs 'goal'", true},
      {R"({"cmd":"goto","id":1,"goal":[1]})", "'goal' must be", true},
      {R"({"cmd":"goto","id":1,"goal":[1,2,3,4]})", "'goal' must be", true},
      {R"({"cmd":"goto","id":1,"goal":["a",2]})", "'x' must be a number", true},
      {R"({"cmd":"goto","id":1,"goal":[1e300,2]})", "'x' must be between", true},
      {R"({"cmd":"goto","id":1,"goal":{"x":1}})", "'goal' must be", true},
      {R"({"cmd":"goto","id":1,"goal":"target","speed":3})", "unknown key 'speed'", true},
      {R"({"cmd":"goto","id":1,"goal":"target","no_reverse":"yes"})", "true or false", true},
      {R"({"cmd":"goto","id":1,"goal":"target","ranking":"fast"})", "'ranking'", true},
      {R"({"cmd":"goto","id":1,"goal":"target","tolerance_mm":-1})", "'tolerance_mm'", true},
      {R"({"cmd":"goto","id":1,"goal":"target","time_limit_s":0})", "'time_limit_s'", true},
      {R"({"cmd":"goto","id":1,"goal":""})", "1-64 characters", true},
      {R"({"cmd":"set_shape","id":1})", "needs 'shape'", true},
      {R"({"cmd":"set_pose","id":1,"pose":[1,2]})", "[x_mm, y_mm, heading_deg]", true},
      {R"({"cmd":"side","id":1,"side":"C"})", "\"A\" or \"B\"", true},
      {R"({"cmd":"status","id":1,"extra":1})", "unknown key 'extra'", true},
      {R"({"cmd":"cancel","id":1,"goal_id":"x"})", "'goal_id' must be an integer", true},
  };
  for (const Case& k : cases) {
    const service::ParseResult r = parse_command(k.line);
    EXPECT_FALSE(r.command) << k.line;
    EXPECT_NE(r.error.find(k.reason), std::string::npos) << k.line << " -> " << r.error;
    EXPECT_EQ(r.id.has_value(), k.has_id) << k.line;
  }
  const std::string huge = R"({"cmd":"status","id":1,"pad":")" + std::string(5000, 'x') + "\"}";
  const service::ParseResult r = parse_command(huge);
  EXPECT_FALSE(r.command);
  EXPECT_NE(r.error.find("longer than"), std::string::npos);
  // Deep nesting within the length limit is refused, not a crash.
  const std::string deep = std::string(2000, '[') + std::string(2000, ']');
  EXPECT_FALSE(parse_command(deep).command);
}

TEST(ServiceEndpoint, ParsesAndRefuses) {
  EXPECT_EQ(service::parse_endpoint("5555").port, 5555);
  EXPECT_EQ(service::parse_endpoint("127.0.0.1:6000").describe(), "127.0.0.1:6000");
  EXPECT_EQ(service::parse_endpoint("/tmp/nav.sock").kind, service::Endpoint::Kind::unix_socket);
  EXPECT_EQ(service::parse_endpoint("unix:nav.sock").path, "nav.sock");
  for (const char* bad : {"", "localhost:5555", "127.0.0.1:99999", "127.0.0.1:", "x:y", "unix:"}) {
    EXPECT_THROW(service::parse_endpoint(bad), Error) << bad;
  }
}

TEST(ServiceLink, RingsAndLegOwnership) {
  run::SpscRing<int, 4> ring;
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(ring.push(i));
  EXPECT_FALSE(ring.push(9));  // full
  int v = -1;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(ring.pop(v));
    EXPECT_EQ(v, i);
  }
  EXPECT_FALSE(ring.pop(v));
  run::ServiceLink link;
  EXPECT_TRUE(link.in_use(1));  // posted, not taken
  link.hold(1);
  EXPECT_TRUE(link.in_use(1));
  EXPECT_TRUE(link.in_use(2));
  link.hold(2);  // the loop moved on
  EXPECT_FALSE(link.in_use(1));
  link.taken(3);  // refused by the loop
  EXPECT_FALSE(link.in_use(3));
  EXPECT_TRUE(link.in_use(2));
  link.hold(0);
  EXPECT_FALSE(link.in_use(2));
  EXPECT_TRUE(link.in_use(4));
}

// --- the match's CAN inputs ---

TEST(MatchSignals, ParsesFrameMatches) {
  run::FrameMatch m = run::parse_frame_match("0F0#01", "--start-frame");
  EXPECT_EQ(m.id, 0x0F0u);
  EXPECT_FALSE(m.extended);
  EXPECT_EQ(m.data_size, 1u);
  m = run::parse_frame_match("18FF0010#", "--estop-frame");
  EXPECT_TRUE(m.extended);
  EXPECT_EQ(m.id, 0x18FF0010u);
  EXPECT_EQ(m.data_size, 0u);
  for (const char* bad : {"", "0F0", "F0#01", "0F0#1", "0F0#0102030405060708AA", "800#",
                          "2FFFFFFF#", "0G0#", "0F0#zz"}) {
    EXPECT_THROW(run::parse_frame_match(bad, "--start-frame"), Error) << bad;
  }
}

TEST(MatchSignals, TakesItsFramesOffTheBusAndPassesTheRest) {
  auto [host, far] = can::make_loopback_pair();
  run::MatchSignalBus bus(*host, run::parse_frame_match("0F0#01", "start"),
                          run::parse_frame_match("0F1#", "estop"));
  const auto frame = [](std::uint32_t id, std::initializer_list<std::uint8_t> data) {
    can::CanFrame f;
    f.id = id;
    f.dlc = static_cast<std::uint8_t>(data.size());
    std::size_t i = 0;
    for (std::uint8_t b : data) f.data[i++] = b;
    return f;
  };
  far->try_send(frame(0x0F0, {0x00}));  // the start's id with other data: not the start
  far->try_send(frame(0x123, {1, 2}));
  can::RxBatch batch;
  bus.poll(can::Duration{0}, batch);
  EXPECT_EQ(batch.frame_count, 2u);
  EXPECT_FALSE(bus.take_start());
  EXPECT_FALSE(bus.estop());
  far->try_send(frame(0x0F0, {0x01, 0x77}));
  far->try_send(frame(0x124, {}));
  bus.poll(can::Duration{0}, batch);
  ASSERT_EQ(batch.frame_count, 1u);
  EXPECT_EQ(batch.frames[0].id, 0x124u);
  EXPECT_TRUE(bus.take_start());
  EXPECT_FALSE(bus.take_start());  // taken
  far->try_send(frame(0x0F1, {}));
  bus.poll(can::Duration{0}, batch);
  EXPECT_EQ(batch.frame_count, 0u);
  EXPECT_TRUE(bus.estop());
  bus.poll(can::Duration{0}, batch);
  EXPECT_TRUE(bus.estop());  // latched
}

// --- the loop in service mode, scripted cycle by cycle ---

const map::Bundle& eurobot() { return test::planned_eurobot(); }

// Simulated time whose next_cycle() plays the strategy: at each cycle the script may post
// commands and reads the loop's events. Counts each cycle's allocations apart from the script's.
class ScriptClock final : public run::CycleClock {
 public:
  ScriptClock(sim::RobotModel& model, std::function<void(int cycle, double t_s)> script)
      : model_(model), script_(std::move(script)) {}
  drive::MonoTime now() override {
    start_ = g_allocations.load();
    return sim::model_time(model_);
  }
  void next_cycle(double cycle_s) override {
    per_cycle.push_back(g_allocations.load() - start_);
    script_(cycle_++, model_.time_s());
    model_.advance(cycle_s);
  }
  std::vector<long> per_cycle;

 private:
  sim::RobotModel& model_;
  std::function<void(int, double)> script_;
  long start_ = 0;
  int cycle_ = 0;
};

struct Harness {
  const map::Bundle& b = eurobot();
  run::RunParams params;
  std::unique_ptr<run::ShapeSet> shapes;
  run::ServiceLink link;
  /// The prepared legs with their sequence numbers, freed like the service frees them (once the
  /// loop is done with one), so that a loop holding on to a freed leg shows under ASan.
  std::vector<std::pair<std::uint64_t, std::unique_ptr<run::PreparedLeg>>> legs;
  std::vector<run::LoopEvent> events;
  std::uint64_t seq = 0;
  std::int64_t next_id = 100;
  Pose start = b.map.find_goal("start")->pose;

  Harness() {
    shapes =
        std::make_unique<run::ShapeSet>(b, std::vector<std::string>{"default", "arm_open"}, params);
  }

  run::PreparedLeg* prepare(Pose goal, const std::string& shape, geometry::Vec2 from,
                            std::uint64_t leg_seq) {
    run::Leg leg;
    leg.goal = goal;
    leg.shape = shape;
    run::ShapeRuntime& rt = shapes->at(shape);
    planning::PathPlanner planner(rt.graph, rt.radius_mm);
    legs.emplace_back(leg_seq, std::make_unique<run::PreparedLeg>(run::prepare_leg(
                                   b, *shapes, leg, from, params, planner, "goal")));
    return legs.back().second.get();
  }
  std::int64_t go(Pose goal, geometry::Vec2 from, const std::string& shape = "default") {
    run::ServiceCommand c;
    c.kind = run::ServiceCommandKind::go;
    c.id = c.goal_id = next_id++;
    c.seq = ++seq;
    c.leg = prepare(goal, shape, from, c.seq);
    EXPECT_TRUE(link.post(c));
    return c.id;
  }
  std::int64_t simple(run::ServiceCommandKind kind, Pose pose = {}) {
    run::ServiceCommand c;
    c.kind = kind;
    c.id = next_id++;
    c.pose = pose;
    EXPECT_TRUE(link.post(c));
    return c.id;
  }
  /// The loop's set-up in service mode against the simulated robot (model, drives) on `clock`.
  run::RunSetup setup(const Pose& from, sim::RobotModel& model, sim::ModelDrives& drives,
                      run::CycleClock& clock, std::ostream& log,
                      volatile std::sig_atomic_t& interrupt) {
    run::RunSetup s;
    s.bundle = &b;
    s.start = from;
    s.params = params;
    s.service = &link;
    s.shapes = shapes.get();
    s.drives = &drives;
    s.clock = &clock;
    s.truth = &model;
    s.log = &log;
    s.interrupt = &interrupt;
    s.supervisor.odometry_stale_s = 3 * b.map.robot.cycle_s;
    s.supervisor.heartbeat_stale_s = 10 * b.map.robot.cycle_s;
    return s;
  }
  void drain() {
    run::LoopEvent e;
    while (link.take_event(e)) events.push_back(e);
    std::erase_if(legs, [&](const auto& l) { return !link.in_use(l.first); });
  }
  const run::LoopEvent* find(run::LoopEventKind kind, std::int64_t id) const {
    for (const run::LoopEvent& e : events) {
      if (e.kind == kind && e.id == id) return &e;
    }
    return nullptr;
  }
};

TEST(ServiceLoop, PlaysAScriptedMatch) {
  Harness h;
  h.params.sim_slip_stddev = 0.0;
  const double match_s = 14.0;  // the last goal is still under way at its end
  sim::RobotModel model(run::simulated_robot_params(h.b, h.params), h.start);
  sim::ModelDrives drives(model);
  volatile std::sig_atomic_t interrupt = 0;
  std::int64_t early = -1, first = -1, second = -1, reshape = -1, cancelled = -1, late = -1,
               pose_set = -1, start_cmd = -1, after_over = -1;
  double start_t = -1, cancel_t = -1;
  int step = 0;
  // A file stream: a string stream's growth would count as the loop's allocations.
  const std::string log_path = testing::TempDir() + "service_match.csv";
  std::ofstream log(log_path);
  ScriptClock clock(model, [&](int cycle, double t) {
    h.drain();
    if (t > 120.0) interrupt = 1;  // a script stuck at a step: the checks below say which
    const auto reached = [&](std::int64_t id) {
      return h.find(run::LoopEventKind::reached, id) != nullptr;
    };
    const geometry::Vec2 here = model.true_pose().position();
    switch (step) {
      case 0:  // before the match: a goal is refused, set_pose and the start are carried out
        early = h.go({1200, 500, 0}, here);
        pose_set = h.simple(run::ServiceCommandKind::set_pose, {450, 500, 0});
        ++step;
        break;
      case 1:
        if (cycle < 5) break;
        start_cmd = h.simple(run::ServiceCommandKind::start_match);
        ++step;
        break;
      case 2:
        if (h.find(run::LoopEventKind::match_started, start_cmd) == nullptr) break;
        start_t = h.find(run::LoopEventKind::match_started, start_cmd)->t_s;
        first = h.go({1300, 450, 0}, here);
        ++step;
        break;
      case 3:
        if (!reached(first)) break;
        second = h.go({2600, 500, 180 * std::numbers::pi / 180}, here);
        ++step;
        break;
      case 4:  // moving: the arm opens
        if (model.true_pose().x_mm < 1700) break;
        {
          run::ServiceCommand c;
          c.kind = run::ServiceCommandKind::reshape;
          c.id = reshape = h.next_id++;
          c.goal_id = second;
          c.seq = ++h.seq;
          c.leg = h.prepare({2600, 500, std::numbers::pi}, "arm_open", here, c.seq);
          EXPECT_TRUE(h.link.post(c));
        }
        ++step;
        break;
      case 5:
        if (!reached(second)) break;
        cancelled = h.go({800, 1300, 0}, here);
        ++step;
        break;
      case 6:
        if (h.find(run::LoopEventKind::started, cancelled) == nullptr) break;
        if (std::abs(drives.feedback().wheels[0].velocity_mm_s) < 400) break;
        cancel_t = t;
        {
          run::ServiceCommand c;
          c.kind = run::ServiceCommandKind::cancel;
          c.id = h.next_id++;
          c.goal_id = cancelled;
          EXPECT_TRUE(h.link.post(c));
        }
        ++step;
        break;
      case 7:  // a goal long enough to be running when the match ends
        if (t < cancel_t + 1.0) break;
        late = h.go({2550, 1750, 0}, here);
        ++step;
        break;
      case 8:
        if (h.find(run::LoopEventKind::match_over, -1) == nullptr) break;
        after_over = h.go({1200, 500, 0}, here);
        ++step;
        break;
      case 9:
        if (t > start_t + match_s + 2.0) interrupt = 1;
        break;
    }
  });
  run::RunSetup setup = h.setup(h.start, model, drives, clock, log, interrupt);
  setup.match_s = match_s;
  h.link.set_client_connected(true);  // the status is published each cycle too
  clock.per_cycle.reserve(100000);
  g_counting = true;
  const run::RunReport r = run::run_mission(setup);
  g_counting = false;
  h.drain();
  EXPECT_EQ(step, 9) << "the script got stuck";
  EXPECT_EQ(r.outcome, run::RunOutcome::reached) << r.message;  // ended by the signal
  EXPECT_EQ(r.contacts, 0);

  const run::LoopEvent* e = h.find(run::LoopEventKind::rejected, early);
  ASSERT_NE(e, nullptr);
  EXPECT_STREQ(e->message, "the match has not started");
  ASSERT_NE(h.find(run::LoopEventKind::done, pose_set), nullptr);
  ASSERT_NE(h.find(run::LoopEventKind::reached, first), nullptr);
  e = h.find(run::LoopEventKind::shape_set, reshape);
  ASSERT_NE(e, nullptr);
  EXPECT_STREQ(e->message, "arm_open");
  ASSERT_NE(h.find(run::LoopEventKind::reached, second), nullptr);
  e = h.find(run::LoopEventKind::failed, cancelled);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->reason, run::FailReason::cancelled);
  e = h.find(run::LoopEventKind::failed, late);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->reason, run::FailReason::match_over);
  e = h.find(run::LoopEventKind::rejected, after_over);
  ASSERT_NE(e, nullptr);
  EXPECT_STREQ(e->message, "the match time is over");

  // The log: the robot moved only within the match; from the first cycle at or past its end,
  // every setpoint is zero; after the cancel it braked to a stand.
  log.close();
  const trajectory::Trajectory rows = trajectory::read_csv(log_path);
  ASSERT_GT(rows.rows.size(), 100u);
  bool stopped_at_end = false;
  double stand_after_cancel_s = -1;
  for (const trajectory::Row& row : rows.rows) {
    const bool zero =
        row.cmd_left_mm_s.value_or(1.0) == 0.0 && row.cmd_right_mm_s.value_or(1.0) == 0.0;
    if (row.t_s < start_t) {
      EXPECT_TRUE(zero) << "moving before the match at " << row.t_s;
    }
    if (row.t_s >= start_t + match_s - 1e-9) {
      EXPECT_TRUE(zero) << "moving after the match at " << row.t_s;
      stopped_at_end = true;
    }
    if (row.t_s > cancel_t && stand_after_cancel_s < 0 && std::abs(row.v_left_mm_s) < 1 &&
        std::abs(row.v_right_mm_s) < 1) {
      stand_after_cancel_s = row.t_s - cancel_t;
    }
  }
  EXPECT_TRUE(stopped_at_end);
  // From 400+ mm/s at 1500 mm/s²: under 0.6 s with a cycle or two of reaction.
  EXPECT_GT(stand_after_cancel_s, 0.0);
  EXPECT_LT(stand_after_cancel_s, 0.7);
  // The last row moving: the cycle before the match end (none at or after it, checked above).
  // No cycle allocates but the one that writes the run's final message.
  int allocating = 0;
  for (std::size_t i = 0; i < clock.per_cycle.size(); ++i) {
    if (clock.per_cycle[i] != 0) {
      ++allocating;
    }
  }
  EXPECT_LE(allocating, 1);
}

TEST(ServiceLoop, EstopAndShapeThatDoesNotFitAreRefused) {
  Harness h;
  const Pose start{2650, 1240, -std::numbers::pi / 2};
  sim::RobotModel model(run::simulated_robot_params(h.b, h.params), start);
  sim::ModelDrives drives(model);
  volatile std::sig_atomic_t interrupt = 0;
  std::int64_t set_arm = -1, goal = -1, estop = -1, after = -1;
  int step = 0;
  double estop_t = -1;
  const std::string log_path = testing::TempDir() + "service_estop.csv";
  std::ofstream log(log_path);
  ScriptClock clock(model, [&](int, double t) {
    h.drain();
    if (t > 60.0) interrupt = 1;  // a script stuck at a step: the checks below say which
    switch (step) {
      case 0: {
        // 20 mm above the ledge (2500-2800 x 1000-1080), facing it: the arm (250 mm ahead of
        // the fulcrum) would reach into it. Refused by the loop's own check.
        run::ServiceCommand c;
        c.kind = run::ServiceCommandKind::set_shape;
        c.id = set_arm = h.next_id++;
        c.shape = &h.shapes->at("arm_open");
        c.shape_name = "arm_open";
        EXPECT_TRUE(h.link.post(c));
        ++step;
        break;
      }
      case 1:
        goal = h.go({1500, 600, 0}, model.true_pose().position());
        ++step;
        break;
      case 2:
        if (std::abs(drives.feedback().wheels[0].velocity_mm_s) < 300) break;
        estop = h.simple(run::ServiceCommandKind::estop);
        estop_t = t;
        ++step;
        break;
      case 3:
        if (t < estop_t + 0.5) break;
        after = h.go({1500, 600, 0}, model.true_pose().position());
        ++step;
        break;
      case 4:
        if (t > estop_t + 2.0) interrupt = 1;
        break;
    }
  });
  run::RunSetup setup = h.setup(start, model, drives, clock, log, interrupt);
  const run::RunReport r = run::run_mission(setup);
  h.drain();
  EXPECT_EQ(step, 4) << "the script got stuck";
  EXPECT_EQ(r.contacts, 0) << r.message;
  EXPECT_EQ(h.find(run::LoopEventKind::shape_set, set_arm), nullptr);
  const run::LoopEvent* refused = h.find(run::LoopEventKind::rejected, set_arm);
  ASSERT_NE(refused, nullptr);
  EXPECT_NE(std::string(refused->message).find("shape 'arm_open' does not fit"), std::string::npos)
      << refused->message;
  const run::LoopEvent* e = h.find(run::LoopEventKind::failed, goal);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->reason, run::FailReason::estop);
  ASSERT_NE(h.find(run::LoopEventKind::done, estop), nullptr);
  e = h.find(run::LoopEventKind::rejected, after);
  ASSERT_NE(e, nullptr);
  EXPECT_STREQ(e->message, "the emergency stop is on");
  // Zero setpoints from the cycle the emergency stop arrived in.
  log.close();
  const trajectory::Trajectory rows = trajectory::read_csv(log_path);
  for (const trajectory::Row& row : rows.rows) {
    if (row.t_s > estop_t + h.b.map.robot.cycle_s + 1e-9) {
      EXPECT_EQ(row.cmd_left_mm_s.value_or(1.0), 0.0) << row.t_s;
      EXPECT_EQ(row.cmd_right_mm_s.value_or(1.0), 0.0) << row.t_s;
    }
  }
}

// The start and emergency-stop inputs (MatchSignals) act within the cycle they are read in.
class FakeSignals final : public run::MatchSignals {
 public:
  bool take_start() noexcept override {
    const bool s = start;
    start = false;
    return s;
  }
  bool estop() const noexcept override { return stop; }
  bool start = false, stop = false;
};

TEST(ServiceLoop, StartAndEmergencyStopInputs) {
  Harness h;
  sim::RobotModel model(run::simulated_robot_params(h.b, h.params), h.start);
  sim::ModelDrives drives(model);
  volatile std::sig_atomic_t interrupt = 0;
  FakeSignals signals;
  std::int64_t goal = -1;
  int step = 0;
  double start_t = -1, estop_t = -1;
  const std::string log_path = testing::TempDir() + "service_inputs.csv";
  std::ofstream log(log_path);
  ScriptClock clock(model, [&](int cycle, double t) {
    h.drain();
    if (t > 60.0) interrupt = 1;
    switch (step) {
      case 0:
        if (cycle < 10) break;
        signals.start = true;  // the pull-cord
        start_t = t;
        ++step;
        break;
      case 1:
        if (h.find(run::LoopEventKind::match_started, -1) == nullptr) break;
        goal = h.go({2600, 500, std::numbers::pi}, model.true_pose().position());
        ++step;
        break;
      case 2:
        if (std::abs(drives.feedback().wheels[0].velocity_mm_s) < 500) break;
        signals.stop = true;
        estop_t = t;
        ++step;
        break;
      case 3:
        if (t > estop_t + 1.0) interrupt = 1;
        break;
    }
  });
  run::RunSetup setup = h.setup(h.start, model, drives, clock, log, interrupt);
  setup.match_s = 100.0;
  setup.signals = &signals;
  run::run_mission(setup);
  h.drain();
  EXPECT_EQ(step, 3) << "the script got stuck";
  const run::LoopEvent* started = h.find(run::LoopEventKind::match_started, -1);
  ASSERT_NE(started, nullptr);
  // Read in the cycle after the script raised it (the script runs between cycles).
  EXPECT_NEAR(started->t_s, start_t + h.b.map.robot.cycle_s, 1e-9);
  ASSERT_NE(h.find(run::LoopEventKind::estop_input, -1), nullptr);
  const run::LoopEvent* failed = h.find(run::LoopEventKind::failed, goal);
  ASSERT_NE(failed, nullptr);
  EXPECT_EQ(failed->reason, run::FailReason::estop);
  log.close();
  for (const trajectory::Row& row : trajectory::read_csv(log_path).rows) {
    if (row.t_s > estop_t + h.b.map.robot.cycle_s + 1e-9) {
      EXPECT_EQ(row.cmd_left_mm_s.value_or(1.0), 0.0) << row.t_s;
    }
  }
}

}  // namespace
