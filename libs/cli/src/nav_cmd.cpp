#include "nav/cli/nav_cmd.hpp"

#include <CLI/CLI.hpp>

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "nav/cli/exit_code.hpp"
#include "nav/core/error.hpp"
#include "nav/geometry/parse.hpp"
#include "nav/service/client.hpp"
#include "tool.hpp"

namespace nav::cli {
namespace {

using nlohmann::json;

struct CmdOptions {
  std::string endpoint, command;
  std::vector<std::string> args;
  std::string shape, ranking;
  bool no_reverse = false, no_wait = false, quiet = false;
  double tolerance_mm = 0.0, time_limit_s = 0.0, timeout_s = 10.0;
  long long id = 1;
};

json goal_of(const std::string& text) {
  if (const auto p = geometry::try_parse_point_or_pose(text)) {
    json g = json::array({p->pose.x_mm, p->pose.y_mm});
    if (p->has_heading) g.push_back(p->pose.theta_rad * 180.0 / 3.14159265358979323846);
    return g;
  }
  return text;  // a goal name: the service knows the map's names
}

// The command line as the service's JSON command.
json command_of(const CmdOptions& o) {
  const auto need = [&](std::size_t n, const char* usage) {
    if (o.args.size() != n) throw Error(std::string("usage: nav-cmd ENDPOINT ") + usage);
  };
  json c = {{"id", o.id}};
  const std::string& k = o.command;
  if (k == "goto") {
    need(1, "goto NAME|X,Y|X,Y,DEG [--shape S] [--no-reverse] ...");
    c["cmd"] = "goto";
    c["goal"] = goal_of(o.args[0]);
    if (!o.shape.empty()) c["shape"] = o.shape;
    if (o.no_reverse) c["no_reverse"] = true;
    if (!o.ranking.empty()) c["ranking"] = o.ranking;
    if (o.tolerance_mm > 0) c["tolerance_mm"] = o.tolerance_mm;
    if (o.time_limit_s > 0) c["time_limit_s"] = o.time_limit_s;
  } else if (k == "cancel") {
    if (o.args.size() > 1) throw Error("usage: nav-cmd ENDPOINT cancel [GOAL_ID]");
    c["cmd"] = "cancel";
    if (!o.args.empty()) c["goal_id"] = std::stoll(o.args[0]);
  } else if (k == "set-shape") {
    need(1, "set-shape SHAPE");
    c["cmd"] = "set_shape";
    c["shape"] = o.args[0];
  } else if (k == "set-pose") {
    need(1, "set-pose X,Y,DEG");
    const geometry::Pose p = geometry::parse_pose(o.args[0], "set-pose");
    c["cmd"] = "set_pose";
    c["pose"] = {p.x_mm, p.y_mm, p.theta_rad * 180.0 / 3.14159265358979323846};
  } else if (k == "side") {
    need(1, "side A|B");
    c["cmd"] = "side";
    c["side"] = o.args[0];
  } else if (k == "send") {
    need(1, "send JSON");
    c = json::parse(o.args[0], nullptr, false);
    if (c.is_discarded()) throw Error("send: not JSON: " + o.args[0]);
  } else {
    need(0, (k + "  (takes no arguments)").c_str());
    c["cmd"] = k;
  }
  return c;
}

int run(const CmdOptions& o, std::ostream& out, const volatile std::sig_atomic_t* interrupt) {
  service::Client client(service::parse_endpoint(o.endpoint));
  const auto interrupted = [&] { return interrupt != nullptr && *interrupt != 0; };
  // The service greets every client first.
  if (const auto hello = client.read_line(o.timeout_s); !hello) {
    throw Error("no greeting from the service at " + o.endpoint);
  } else if (o.command == "watch" || o.command == "hello") {
    out << *hello << "\n" << std::flush;
    if (o.command == "hello") return code(ExitCode::ok);
  }
  if (o.command == "watch") {
    while (!interrupted()) {
      const auto line = client.read_line(0.5);
      if (line) out << *line << "\n" << std::flush;
      if (client.closed()) return code(ExitCode::failed);
    }
    return code(ExitCode::ok);
  }
  const json cmd = command_of(o);
  client.send_line(cmd.dump());
  const json id = cmd.contains("id") ? cmd["id"] : json(nullptr);
  bool accepted = false;
  while (!interrupted()) {
    // Waiting for the reply: --timeout-s; following a goal: as long as it takes.
    const auto line = client.read_line(accepted ? 1.0 : o.timeout_s);
    if (!line) {
      if (client.closed()) throw Error("the service closed the connection");
      if (!accepted) throw Error("no reply within " + std::to_string(o.timeout_s) + " s");
      continue;
    }
    const json e = json::parse(*line, nullptr, false);
    if (e.is_discarded() || !e.contains("event")) continue;
    const std::string ev = e["event"].get<std::string>();
    const bool mine = e.contains("id") && e["id"] == id;
    if (!mine) continue;
    if (ev != "progress" || !o.quiet) out << *line << "\n" << std::flush;
    if (ev == "rejected") return code(ExitCode::failed);
    if (ev == "status" || ev == "hello") return code(ExitCode::ok);
    if (ev == "accepted") {
      accepted = true;
      if (o.command != "goto" || o.no_wait) return code(ExitCode::ok);
    }
    if (ev == "reached") return code(ExitCode::ok);
    if (ev == "failed") return code(ExitCode::failed);
  }
  return code(ExitCode::failed);
}

}  // namespace

int nav_cmd_main(int argc, const char* const* argv, std::ostream& out, std::ostream& err,
                 const volatile std::sig_atomic_t* interrupt) {
  CLI::App app{
      "nav-cmd: talk to nav-run's navigation service (nav-run BUNDLE --serve ENDPOINT).\n"
      "Sends one command and prints the service's replies and events as JSON lines "
      "(docs/service.md).\n"
      "Commands: goto NAME|X,Y|X,Y,DEG (waits for reached/failed), cancel [GOAL_ID], stop, "
      "set-shape SHAPE, set-pose X,Y,DEG, side A|B, start (the match clock), estop, status, "
      "hello, watch (every event until Ctrl-C), send JSON (a raw command).\n"
      "Exit codes: 0 done (goto: reached), 1 failed or rejected, 2 bad usage or no service.",
      "nav-cmd"};
  CmdOptions o;
  app.add_option("ENDPOINT", o.endpoint, "the service: PORT, HOST:PORT, unix:PATH or a socket path")
      ->required();
  app.add_option("COMMAND", o.command,
                 "goto, cancel, stop, set-shape, set-pose, side, start, "
                 "estop, status, hello, watch, send")
      ->required()
      ->check(CLI::IsMember({"goto", "cancel", "stop", "set-shape", "set-pose", "side", "start",
                             "estop", "status", "hello", "watch", "send"}));
  app.add_option("ARGS", o.args, "the command's arguments");
  app.add_option("--shape", o.shape, "goto: the robot shape for the goal (e.g. arm_open)");
  app.add_flag("--no-reverse", o.no_reverse, "goto: never drive backwards");
  app.add_option("--ranking", o.ranking, "goto: dwa or gdwa-rhc")
      ->check(CLI::IsMember({"dwa", "gdwa-rhc"}));
  app.add_option("--tolerance-mm", o.tolerance_mm, "goto: the goal's position tolerance")
      ->check(CLI::PositiveNumber);
  app.add_option("--time-limit-s", o.time_limit_s, "goto: the goal's time limit")
      ->check(CLI::PositiveNumber);
  app.add_flag("--no-wait", o.no_wait, "goto: return once accepted");
  app.add_flag("--quiet", o.quiet, "goto: leave out the progress events");
  app.add_option("--id", o.id, "the command's id")->capture_default_str();
  app.add_option("--timeout-s", o.timeout_s, "wait this long for the service's reply")
      ->capture_default_str();
  if (const auto rc = parse_command_line(app, argc, argv, out, err)) return *rc;
  return guarded("nav-cmd", err, [&] { return run(o, out, interrupt); });
}

}  // namespace nav::cli
