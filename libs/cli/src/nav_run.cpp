#include "nav/cli/nav_run.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <ostream>

#include "default_drives.hpp"
#include "nav/can/bus_health.hpp"
#include "nav/can/bus_spec.hpp"
#include "nav/can/candump_log.hpp"
#include "nav/can/drive_config.hpp"
#include "nav/can/wheel_drives.hpp"
#include "nav/core/atomic_file.hpp"
#include "nav/core/error.hpp"
#include "nav/geometry/parse.hpp"
#include "nav/map/bundle.hpp"
#include "nav/map/symmetry.hpp"
#include "nav/run/feasibility.hpp"
#include "nav/run/match_signals.hpp"
#include "nav/run/mission.hpp"
#include "nav/run/opponents.hpp"
#include "nav/run/params.hpp"
#include "nav/run/realtime_clock.hpp"
#include "nav/run/replay_clock.hpp"
#include "nav/run/runner.hpp"
#include "nav/run/sensor_feed.hpp"
#include "nav/run/shapes.hpp"
#include "nav/run/simulated.hpp"
#include "nav/sensing/sensors_config.hpp"
#include "nav/service/protocol.hpp"
#include "nav/service/server.hpp"
#include "tool.hpp"

namespace nav::cli {
namespace {

// What touches the robot, owned outside the guarded body so that the failure hook can still
// command the drives to zero after an exception left it (destroyed in reverse: clocks, drives,
// then the bus they talk over).
struct Robot {
  std::unique_ptr<can::Bus> bus;
  // The live sensors (--sensors): the frames they send are taken off the bus before the drives
  // see it (the tap), datagrams from the UDP endpoint.
  std::unique_ptr<sensing::CanSensorCodec> sensor_codec;
  std::unique_ptr<sensing::SensorTapBus> sensor_tap;
  std::unique_ptr<sensing::UdpReceiver> sensor_udp;
  std::unique_ptr<run::LiveSensorFeed> sensor_feed;
  std::unique_ptr<run::MatchSignalBus> signals;  ///< the start and emergency-stop frames
  std::unique_ptr<can::BusWheelDrives> drives;
  std::unique_ptr<run::RealtimeClock> real_clock;
  std::unique_ptr<run::ReplayClock> replay_clock;
  // The navigation service (--serve): the shapes it prepares goals with, its link to the loop
  // and its thread (stopped before the rest goes).
  std::unique_ptr<run::ShapeSet> shapes;
  std::unique_ptr<run::ServiceLink> link;
  std::unique_ptr<service::NavService> service;
};

// One line on what the sensors gave: measurements used and refused, tracks, bad input.
std::string describe_sensing(const run::RunReport& r, const Robot& robot) {
  const estimate::PoseFilterCounters& c = r.localisation;
  char line[400];
  std::snprintf(line, sizeof line,
                "sensing: %llu pose measurements accepted, %llu gated out, %llu too old "
                "(%llu replayed late), largest 1-sigma %.1f mm; %llu tracks started",
                static_cast<unsigned long long>(c.accepted),
                static_cast<unsigned long long>(c.rejected_gate),
                static_cast<unsigned long long>(c.rejected_too_old),
                static_cast<unsigned long long>(c.replays), r.max_sigma_mm,
                static_cast<unsigned long long>(r.tracks_started));
  std::string text = line;
  if (robot.sensor_udp) {
    const sensing::UdpStats& u = robot.sensor_udp->stats();
    std::snprintf(line, sizeof line, "; udp %llu datagrams, %llu malformed",
                  static_cast<unsigned long long>(u.datagrams),
                  static_cast<unsigned long long>(u.malformed));
    text += line;
    if (u.malformed > 0)
      text += std::string(" (first: ") + sensing::to_string(u.first_error.error) + ")";
  }
  if (robot.sensor_codec) {
    const sensing::CanDecodeStats& k = robot.sensor_codec->stats();
    std::snprintf(line, sizeof line, "; can %llu sensor frames, %llu malformed",
                  static_cast<unsigned long long>(k.messages + k.not_detected + k.malformed),
                  static_cast<unsigned long long>(k.malformed));
    text += line;
  }
  return text;
}

int run(const NavRunOptions& o, Robot& robot, std::ostream& out, std::ostream& err,
        const volatile std::sig_atomic_t* interrupt) {
  // Everything that can be wrong with the input is checked before the robot is touched.
  const can::BusSpec spec = can::parse_bus_spec(o.bus);
  const bool simulated = spec.kind == can::BusKind::sim;
  if (simulated && !o.can_log.empty()) {
    throw Error("--can-log needs a CAN bus (--bus socketcan:|slcan:|udp:|log:), not sim");
  }
  if (simulated && !o.drives.empty()) {
    throw Error("--drives needs a CAN bus (--bus socketcan:|slcan:|udp:|log:), not sim");
  }
  const can::DriveConfig drive_config =
      o.drives.empty() ? can::load_drive_config_string(kDefaultDrivesYaml, kDefaultDrivesName)
                       : can::load_drive_config_file(o.drives);
  geometry::Pose start = geometry::parse_pose(o.start, "--start");
  const bool serving = !o.serve.empty();
  if (serving && (!o.mission.empty() || !o.goal.empty())) {
    throw Error("--serve takes its goals from the strategy: no --goal or --mission with it");
  }
  if (!serving && o.mission.empty() && o.goal.empty()) {
    throw Error("give --goal NAME|X,Y[,DEG], --mission FILE or --serve ENDPOINT");
  }
  if (!serving && (o.match_s > 0 || o.strategy_timeout_s > 0)) {
    throw Error("--match-s and --strategy-timeout-s are the service's (--serve)");
  }
  if (o.side != "A" && o.side != "B") throw Error("--side '" + o.side + "': expected A or B");
  if (o.on_strategy_loss != "stop" && o.on_strategy_loss != "finish") {
    throw Error("--on-strategy-loss '" + o.on_strategy_loss + "': expected stop or finish");
  }
  if (!simulated && o.sim_speed >= 0) throw Error("--sim-speed is for --bus sim");
  if ((!o.start_frame.empty() || !o.estop_frame.empty()) && (!serving || simulated)) {
    throw Error(
        "--start-frame and --estop-frame are the service's inputs on a CAN bus "
        "(--serve with --bus socketcan:|slcan:|udp:)");
  }
  std::optional<run::FrameMatch> start_frame, estop_frame;
  if (!o.start_frame.empty()) start_frame = run::parse_frame_match(o.start_frame, "--start-frame");
  if (!o.estop_frame.empty()) estop_frame = run::parse_frame_match(o.estop_frame, "--estop-frame");
  const auto ranking = o.ranking.empty() ? std::nullopt : dwa::parse_ranking(o.ranking);
  if (!o.ranking.empty() && !ranking) {
    throw Error("--ranking '" + o.ranking + "': expected dwa or gdwa-rhc");
  }
  const auto sampling = o.sampling.empty() ? std::nullopt : dwa::parse_sampler_kind(o.sampling);
  if (!o.sampling.empty() && !sampling) {
    throw Error("--sampling '" + o.sampling +
                "': expected grid, radial, stochastic-grid or stochastic-radial");
  }
  if (o.opponents.size() > run::OpponentDiscs::kCapacity) {
    throw Error("at most " + std::to_string(run::OpponentDiscs::kCapacity) +
                " --opponent files, not " + std::to_string(o.opponents.size()));
  }
  const map::Bundle bundle = map::read_bundle(o.bundle);
  run::RunParams params;
  if (!o.params.empty()) params = run::load_params_file(o.params, params);
  std::optional<sensing::SensorsConfig> sensors;
  if (!o.sensors.empty()) {
    sensors = sensing::load_sensors_config_file(o.sensors);
    params.pose_filter = sensors->pose_filter;
    params.tracker = sensors->tracker;
  }
  if (ranking) params.controller.ranking = *ranking;
  if (sampling) params.controller.sampler.kind = *sampling;
  if (o.seed >= 0) params.seed = static_cast<std::uint64_t>(o.seed);
  params.controller.sampler.seed = params.seed;
  if (o.no_reverse) params.controller.no_reverse = true;
  if (o.no_global) params.global_planning = false;
  if (o.time_limit_s > 0) params.time_limit_s = o.time_limit_s;

  // Side B: the strategy's poses (start, goals, missions) are mirrored onto the table.
  const std::optional<map::Symmetry>& symmetry = bundle.map.symmetry;
  if (o.side == "B" && !symmetry) {
    throw Error(
        "--side B needs a map that declares its symmetry (symmetry: in the map, "
        "docs/map-format.md)");
  }
  const auto to_table = [&](const geometry::Pose& p) {
    return o.side == "B" ? symmetry->mirror(p) : p;
  };
  start = to_table(start);

  run::RunSetup setup;
  setup.bundle = &bundle;
  setup.start = start;
  std::optional<geometry::Pose> true_start;
  if (simulated) {
    true_start = geometry::Pose{start.x_mm + params.sim_start_error.x_mm,
                                start.y_mm + params.sim_start_error.y_mm,
                                start.theta_rad + params.sim_start_error.theta_rad};
  }
  if (serving) {
    if (bundle.find_shape(o.shape) == nullptr) {
      throw Error("the bundle has no robot shape '" + o.shape + "'");
    }
    run::check_start_feasibility(bundle, o.shape, start, params, true_start);
    setup.initial_shape = o.shape;
    setup.match_s = o.match_s;
  } else {
    if (!o.mission.empty()) {
      setup.mission = run::load_mission_file(o.mission, bundle.map);
    } else {
      run::Leg leg = run::parse_goal_argument(o.goal, bundle.map);
      leg.shape = o.shape;
      setup.mission.legs.push_back(leg);
    }
    for (run::Leg& leg : setup.mission.legs) {
      if (bundle.find_shape(leg.shape) == nullptr) {
        throw Error("the bundle has no robot shape '" + leg.shape + "'");
      }
      if (o.side == "B") {
        // The mirrored goal keeps a name only where the map has a goal there (its NF).
        const map::Goal* named = bundle.map.find_goal(leg.goal_name);
        const map::Goal* image =
            named != nullptr ? map::find_mirror_goal(bundle.map, *named) : nullptr;
        leg.goal = to_table(leg.goal);
        leg.goal_name = image != nullptr ? image->name : "";
      }
    }
    // A start or goal the outline cannot occupy is refused here, before the bus, the drives or
    // the log exist; a goal without a heading that fits only at some gets one (and must end at
    // it: final_heading).
    const std::vector<run::ChosenHeading> chosen =
        run::check_mission_feasibility(bundle, setup.mission, start, params, true_start);
    for (const run::ChosenHeading& c : chosen) {
      const run::Leg& leg = setup.mission.legs[c.leg];
      out << "goal " << c.leg + 1 << " " << run::describe_point(leg.goal.position())
          << ": the outline fits only at some headings there; the robot ends at "
          << run::describe_degrees(c.heading_rad)
          << ", the fitting heading nearest to the bearing it arrives on ("
          << run::describe_degrees(c.bearing_rad) << ")\n"
          << std::flush;
    }
  }
  std::vector<run::OpponentScript> opponents;
  for (const std::string& file : o.opponents) opponents.push_back(run::load_opponent_file(file));
  setup.opponents = opponents;
  setup.params = params;

  if (serving) {
    // Every shape of the bundle (a goal may ask for any), the link and the service thread; the
    // endpoint is bound here, before the bus or the drives exist (a bad or busy one: exit 2).
    // Its thread starts just before the loop.
    std::vector<std::string> names;
    for (const map::ShapeGeometry& shape : bundle.shapes) names.push_back(shape.shape);
    robot.shapes = std::make_unique<run::ShapeSet>(bundle, names, params);
    robot.link = std::make_unique<run::ServiceLink>();
    service::ServiceOptions so;
    so.strategy_timeout_s = o.strategy_timeout_s;
    so.stop_on_loss = o.on_strategy_loss == "stop";
    so.side = o.side[0];
    so.match_s = o.match_s;
    const service::Endpoint endpoint = service::parse_endpoint(o.serve);
    robot.service = std::make_unique<service::NavService>(bundle, *robot.shapes, setup.params,
                                                          *robot.link, endpoint, so);
    setup.service = robot.link.get();
    setup.shapes = robot.shapes.get();
    out << "nav-run: serving " << endpoint.describe()
        << (robot.service->port() != endpoint.port
                ? " (port " + std::to_string(robot.service->port()) + ")"
                : std::string())
        << ", protocol " << service::kProtocol << "\n"
        << std::flush;
  }

  // The robot: the built-in simulation in simulated time, or drives on a CAN bus in real time
  // (then the log's pose is the estimate: there is no truth to show).
  std::unique_ptr<can::Bus>& bus = robot.bus;
  can::RecordingBus* recording = nullptr;
  can::LogReplayBus* replay = nullptr;
  if (!simulated) {
    bus = can::open_bus(spec);
    replay = dynamic_cast<can::LogReplayBus*>(bus.get());
    if (!o.can_log.empty()) {
      auto rec = std::make_unique<can::RecordingBus>(std::move(bus), o.can_log);
      recording = rec.get();
      bus = std::move(rec);
    }
    can::Bus* drive_bus = bus.get();
    if (sensors) {
      robot.sensor_codec = std::make_unique<sensing::CanSensorCodec>(*sensors);
      robot.sensor_tap = std::make_unique<sensing::SensorTapBus>(*bus, *robot.sensor_codec);
      drive_bus = robot.sensor_tap.get();
      if (sensors->udp.enabled) {
        robot.sensor_udp =
            std::make_unique<sensing::UdpReceiver>(sensors->udp.port, sensors->udp.host);
      }
      robot.sensor_feed = std::make_unique<run::LiveSensorFeed>(
          robot.sensor_udp.get(), robot.sensor_tap.get(),
          static_cast<std::size_t>(sensors->udp.max_datagrams_per_cycle));
      setup.sensors = robot.sensor_feed.get();
      setup.opponents_from_sensors = true;
      setup.margin_follows_sigma = true;
    }
    if (start_frame || estop_frame) {
      robot.signals = std::make_unique<run::MatchSignalBus>(*drive_bus, start_frame, estop_frame);
      drive_bus = robot.signals.get();
      setup.signals = robot.signals.get();
    }
    robot.drives = can::make_wheel_drives(*drive_bus, drive_config);
    setup.drives = robot.drives.get();
    if (replay != nullptr) {
      // A replay runs on the log's clock, cycle for cycle as recorded, not in real time.
      robot.replay_clock = std::make_unique<run::ReplayClock>(*replay, *robot.drives);
      setup.clock = robot.replay_clock.get();
    } else {
      robot.real_clock = std::make_unique<run::RealtimeClock>();
      setup.clock = robot.real_clock.get();
    }
    setup.supervisor = can::supervisor_limits(drive_config);
  }
  setup.interrupt = interrupt;

  // The log is written to a temporary file beside it and renamed at the end, complete.
  std::optional<AtomicFileWriter> log;
  if (!o.log.empty()) {
    log.emplace(o.log);
    setup.log = &log->stream();
  }
  if (robot.service) robot.service->start();
  const double sim_speed = o.sim_speed >= 0 ? o.sim_speed : serving ? 1.0 : 0.0;
  const run::RunReport r =
      simulated ? run::run_simulated(setup, sim_speed) : run::run_mission(setup);
  if (robot.service) robot.service->stop();
  if (recording != nullptr) recording->flush();
  if (log) log->commit();

  char line[400];
  const double ratio = r.shortest_mm > 0 ? r.path_length_mm / r.shortest_mm : NAN;
  std::snprintf(line, sizeof line,
                "%s: %s | time %.2f s | path %.0f mm (%.2f x shortest %.0f mm) | min clearance "
                "%.1f mm | %d cycles | worst cycle %.2f ms\n",
                run::to_string(r.outcome), r.message.c_str(), r.time_s, r.path_length_mm, ratio,
                r.shortest_mm, r.min_clearance_mm, r.cycles, r.worst_cycle_ms);
  std::string text = line;
  if (robot.real_clock) {
    // The real-time schedule: how late cycles started (the machine was busy).
    std::snprintf(line, sizeof line, "%s: %d cycles started a period late, worst %.1f ms late\n",
                  bus->name().c_str(), robot.real_clock->overruns(),
                  1e3 * robot.real_clock->worst_lateness_s());
    text += line;
  }
  if (robot.drives) {
    // What the bus reported besides frames: bad input, error frames, lost datagrams.
    text += can::describe_bus_health(bus->name(), robot.drives->feedback().bus) + "\n";
  }
  if (sensors || params.sim_sensors.localisation_enabled || params.sim_sensors.detector_enabled) {
    text += describe_sensing(r, robot) + "\n";
  }
  if (replay != nullptr) {
    // A deterministic controller fed the recorded frames must send the recorded commands.
    const can::ReplayMatch& m = replay->match();
    std::snprintf(line, sizeof line,
                  "%s: replay: %zu of %zu recorded cycles sent as recorded (%zu of %zu frames "
                  "differ, %zu recorded frames not sent)\n",
                  bus->name().c_str(), m.cycles_matched, m.cycles, m.frames_unmatched,
                  m.frames_sent, replay->recorded_sends_left());
    text += line;
  }
  (r.exit_code() == 0 ? out : err) << text;
  return r.exit_code();
}

}  // namespace

int run_nav_run(const NavRunOptions& options, std::ostream& out, std::ostream& err,
                const volatile std::sig_atomic_t* interrupt) {
  Robot robot;
  return guarded(
      "nav-run", err, [&] { return run(options, robot, out, err, interrupt); },
      [&] {
        // A failure after the drives exist commands them to stop before anything else.
        if (robot.drives) robot.drives->send_velocity(0.0, 0.0);
      });
}

int nav_run_main(int argc, const char* const* argv, std::ostream& out, std::ostream& err,
                 const volatile std::sig_atomic_t* interrupt) {
  CLI::App app{
      "nav-run: load a bundle built by nav-map build and drive the robot to a goal.\n"
      "Plans with the tangent graph, follows it with DWA ranking or descends the navigation "
      "function with GDWA/RHC, at the map's control period.\n"
      "Units: mm, degrees on the command line. Exit codes: 0 goal reached, 1 the run failed "
      "(not reached in time, no path, collision, drive fault), 2 bad input or usage (also a "
      "start or goal the robot cannot occupy, refused before it moves: docs/cli.md).",
      "nav-run"};
  NavRunOptions o;
  app.add_option("BUNDLE", o.bundle, "bundle directory (nav-map build MAP -o BUNDLE)")->required();
  app.add_option("--start", o.start, "start pose X,Y,DEG: fulcrum in mm, heading in degrees")
      ->required();
  app.add_option("--goal", o.goal,
                 "a goal name of the map, or X,Y (mm) or X,Y,DEG (then the robot turns to DEG "
                 "at the end; for X,Y where the outline fits only at some headings, to the "
                 "fitting one nearest to the bearing it arrives on)");
  app.add_option(
      "--mission", o.mission,
      "mission YAML: a list of legs {goal, shape, no_reverse, ranking} (docs/tuning.md)");
  app.add_option("--bus", o.bus,
                 "robot link: sim (built-in simulated robot), socketcan:IFACE, "
                 "slcan:TTY[@BAUD][,bitrate=N], udp:HOST:PORT[:LOCALPORT] (cannelloni), "
                 "log:FILE (replay a candump -L log cycle for cycle on its own clock); docs/can.md")
      ->capture_default_str();
  app.add_option("--drives", o.drives,
                 "drive configuration YAML tablenav-drives/1 (default: the built-in "
                 "config/drives-odrive.yaml)");
  app.add_option("--can-log", o.can_log,
                 "record every CAN frame sent and received, candump -L format");
  app.add_option("--ranking", o.ranking,
                 "dwa (follow the tangent-graph path) or gdwa-rhc (NF descent)")
      ->check(CLI::IsMember({"dwa", "gdwa-rhc"}));
  app.add_option("--sampling", o.sampling, "grid, radial, stochastic-grid or stochastic-radial")
      ->check(CLI::IsMember({"grid", "radial", "stochastic-grid", "stochastic-radial"}));
  app.add_option("--shape", o.shape, "robot shape for a single --goal")->capture_default_str();
  app.add_option("--log", o.log, "trajectory CSV (t_s,x_mm,y_mm,theta_rad,...: docs/cli.md)");
  app.add_option("--params", o.params, "parameters YAML (every tunable: docs/tuning.md)");
  app.add_option("--opponent", o.opponents,
                 "scripted opponent YAML {radius_mm, speed_mm_s, waypoints, give_way_mm} "
                 "(--bus sim; repeat for up to four). With sim.detector in --params the "
                 "controller sees them only through the simulated detector")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_option("--sensors", o.sensors,
                 "live sensors YAML tablenav-sensors/1: pose and other robots from a UDP "
                 "endpoint or CAN frames on the bus, the pose filter's and tracker's "
                 "parameters (docs/sensing.md)");
  app.add_option("--seed", o.seed, "seed of the stochastic samplers and the simulated slip");
  app.add_flag("--no-reverse", o.no_reverse, "never drive backwards");
  app.add_flag("--no-global", o.no_global,
               "no tangent-graph path: DWA aims straight at the goal (shows local minima)");
  app.add_option("--time-limit-s", o.time_limit_s, "time limit per goal in s (default 60)");
  app.add_option("--serve", o.serve,
                 "run as the robot's navigation service: goals from a strategy program over "
                 "PORT or HOST:PORT (TCP, e.g. 127.0.0.1:5555) or a Unix socket path, one JSON "
                 "object per line (docs/service.md); runs until SIGINT/SIGTERM");
  app.add_option("--match-s", o.match_s,
                 "service: the match lasts this long (Eurobot: 100) from the start command; "
                 "goals are refused before it, and at its end every motion stops for good")
      ->check(CLI::PositiveNumber);
  app.add_option("--strategy-timeout-s", o.strategy_timeout_s,
                 "service: a strategy whose goal runs and that sends nothing for this long "
                 "counts as lost, like one that disconnects (default: only a disconnect)")
      ->check(CLI::PositiveNumber);
  app.add_option("--on-strategy-loss", o.on_strategy_loss,
                 "service: what a lost strategy means for its goal: stop, or finish it")
      ->check(CLI::IsMember({"stop", "finish"}))
      ->capture_default_str();
  app.add_option("--side", o.side,
                 "team side: A as given, B mirrors the start, goals, missions and the service's "
                 "coordinates across the map's symmetry (one strategy for both colours)")
      ->check(CLI::IsMember({"A", "B"}))
      ->capture_default_str();
  app.add_option("--start-frame", o.start_frame,
                 "service on a CAN bus: the frame that starts the match clock (the pull-cord), "
                 "ID#DATA as for cansend (DATA: the prefix the data must start with)");
  app.add_option("--estop-frame", o.estop_frame,
                 "service on a CAN bus: the emergency-stop frame, ID#DATA; seen once, the robot "
                 "stops for good");
  app.add_option("--sim-speed", o.sim_speed,
                 "--bus sim: run at this many times real time (0: as fast as possible; "
                 "default 0, with --serve 1)")
      ->check(CLI::NonNegativeNumber);
  if (const auto rc = parse_command_line(app, argc, argv, out, err)) return *rc;
  return run_nav_run(o, out, err, interrupt);
}

}  // namespace nav::cli
