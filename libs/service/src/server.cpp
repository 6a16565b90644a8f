#include "nav/service/server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <pthread.h>
#include <sched.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <list>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <numbers>
#include <vector>

#include "nav/collision/free_distance.hpp"
#include "nav/core/error.hpp"
#include "nav/map/symmetry.hpp"
#include "nav/run/feasibility.hpp"
#include "nav/run/shapes.hpp"
#include "nav/service/protocol.hpp"

namespace nav::service {

using nlohmann::json;

std::string Endpoint::describe() const {
  return kind == Kind::tcp ? host + ":" + std::to_string(port) : "unix:" + path;
}

Endpoint parse_endpoint(const std::string& text) {
  Endpoint e;
  if (text.rfind("unix:", 0) == 0 || text.find('/') != std::string::npos) {
    e.kind = Endpoint::Kind::unix_socket;
    e.path = text.rfind("unix:", 0) == 0 ? text.substr(5) : text;
    if (e.path.empty() || e.path.size() >= sizeof(sockaddr_un{}.sun_path)) {
      throw Error("--serve '" + text + "': a Unix socket path of 1-107 characters");
    }
    return e;
  }
  const std::size_t colon = text.rfind(':');
  const std::string port = colon == std::string::npos ? text : text.substr(colon + 1);
  if (colon != std::string::npos) e.host = text.substr(0, colon);
  in_addr addr{};
  char* end = nullptr;
  const long p = std::strtol(port.c_str(), &end, 10);
  if (port.empty() || *end != '\0' || p < 0 || p > 65535 ||
      ::inet_pton(AF_INET, e.host.c_str(), &addr) != 1) {
    throw Error("--serve '" + text +
                "': expected PORT, HOST:PORT (numeric IPv4, e.g. 127.0.0.1:5555), "
                "unix:PATH or a socket path");
  }
  e.port = static_cast<int>(p);
  return e;
}

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

double round1(double v) { return std::round(v * 10.0) / 10.0; }
// Times to the millisecond: a cycle is 10-50 ms.
double round_ms(double t_s) { return std::round(t_s * 1000.0) / 1000.0; }
double degrees(double rad) { return rad * 180.0 / std::numbers::pi; }

json pose_json(const geometry::Pose& p) {
  return json::array({round1(p.x_mm), round1(p.y_mm), round1(degrees(p.theta_rad))});
}

// One client's connection (nav::service::Client is the other end).
struct Connection {
  int fd = -1;
  std::uint64_t serial = 0;
  std::string in, out;
  bool discarding = false;  ///< skipping the rest of an over-long line
  bool closing = false;
  Clock::time_point last_heard = Clock::now();
};

// A command waiting for the loop's verdict: who asked, with which id.
struct Pending {
  std::uint64_t client = 0;
  std::int64_t client_id = 0;
  service::CommandKind kind = CommandKind::status;
};

// A goal the service prepared: kept until the loop is done with its leg.
struct OwnedLeg {
  std::uint64_t seq = 0;
  std::unique_ptr<run::PreparedLeg> leg;
};

// What the service remembers of a goal: who owns it and its id there.
struct GoalInfo {
  std::uint64_t client = 0;
  std::int64_t client_id = 0;
  run::Leg leg;  ///< as prepared (table coordinates)
  Clock::time_point started;
  double started_t_s = 0.0;
};

}  // namespace

struct NavService::Impl {
  const map::Bundle& bundle;
  run::ShapeSet& shapes;
  const run::RunParams& params;
  run::ServiceLink& link;
  Endpoint endpoint;
  ServiceOptions options;
  int listen_fd = -1, wake_fd = -1;
  std::thread thread;
  std::atomic<bool> running{false};
  std::list<Connection> clients;
  std::uint64_t next_serial = 1;
  std::int64_t next_internal_id = 1;
  std::uint64_t next_seq = 1;
  std::map<std::int64_t, Pending> pending;  ///< by internal id
  std::map<std::int64_t, GoalInfo> goals;   ///< by internal id (goal commands)
  std::list<OwnedLeg> legs;
  std::map<std::string, std::unique_ptr<planning::PathPlanner>> planners;  ///< this thread's
  std::int64_t current_goal = -1;  ///< internal id of the goal the loop follows (its events)
  bool loss_reported = false;
  char side;
  double last_progress_t_s = -1e9;  ///< loop time of the last progress event
  /// The status's cycle when the first client connected (older statuses are stale).
  std::uint64_t stale_cycle = 0;
  mutable std::mutex stats_mutex;
  ServiceStats stats;

  Impl(const map::Bundle& b, run::ShapeSet& s, const run::RunParams& p, run::ServiceLink& l,
       const Endpoint& e, const ServiceOptions& o)
      : bundle(b), shapes(s), params(p), link(l), endpoint(e), options(o), side(o.side) {
    for (const std::string& name : shapes.names()) {
      const run::ShapeRuntime& rt = shapes.at(name);
      planners[name] = std::make_unique<planning::PathPlanner>(rt.graph, rt.radius_mm);
    }
    bind();
    wake_fd = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
    if (wake_fd < 0) throw Error(std::string("eventfd: ") + std::strerror(errno));
  }
  ~Impl() {
    for (Connection& c : clients) ::close(c.fd);
    if (listen_fd >= 0) ::close(listen_fd);
    if (wake_fd >= 0) ::close(wake_fd);
    if (endpoint.kind == Endpoint::Kind::unix_socket) ::unlink(endpoint.path.c_str());
  }

  void bind() {
    if (endpoint.kind == Endpoint::Kind::tcp) {
      listen_fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
      if (listen_fd < 0) throw Error(std::string("socket: ") + std::strerror(errno));
      const int one = 1;
      ::setsockopt(listen_fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
      sockaddr_in a{};
      a.sin_family = AF_INET;
      a.sin_port = htons(static_cast<std::uint16_t>(endpoint.port));
      ::inet_pton(AF_INET, endpoint.host.c_str(), &a.sin_addr);
      if (::bind(listen_fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
        throw Error("--serve " + endpoint.describe() + ": cannot bind: " + std::strerror(errno));
      }
      socklen_t len = sizeof a;
      ::getsockname(listen_fd, reinterpret_cast<sockaddr*>(&a), &len);
      endpoint.port = ntohs(a.sin_port);
    } else {
      listen_fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
      if (listen_fd < 0) throw Error(std::string("socket: ") + std::strerror(errno));
      sockaddr_un a{};
      a.sun_family = AF_UNIX;
      std::strncpy(a.sun_path, endpoint.path.c_str(), sizeof a.sun_path - 1);
      // A socket file left by a previous run that nobody listens on any more is replaced.
      if (::connect(listen_fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0) {
        throw Error("--serve " + endpoint.describe() + ": another service listens there");
      }
      ::close(listen_fd);
      listen_fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
      ::unlink(endpoint.path.c_str());
      if (::bind(listen_fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
        throw Error("--serve " + endpoint.describe() + ": cannot bind: " + std::strerror(errno));
      }
    }
    if (::listen(listen_fd, 4) != 0) {
      throw Error("--serve " + endpoint.describe() + ": cannot listen: " + std::strerror(errno));
    }
  }

  // --- output ---
  void send(Connection& c, const json& j) {
    if (c.closing) return;
    c.out += j.dump();
    c.out += '\n';
    if (c.out.size() > options.max_output_bytes) {
      c.closing = true;  // it reads nothing: let it go rather than grow without bound
      std::lock_guard<std::mutex> lock(stats_mutex);
      ++stats.dropped_clients;
    }
  }
  Connection* find_client(std::uint64_t serial) {
    for (Connection& c : clients) {
      if (c.serial == serial) return &c;
    }
    return nullptr;
  }
  void send_to(std::uint64_t serial, const json& j) {
    if (Connection* c = find_client(serial)) send(*c, j);
  }
  void broadcast(const json& j) {
    for (Connection& c : clients) send(c, j);
  }
  void reject(Connection& c, std::optional<std::int64_t> id, const std::string& reason,
              const std::string& message) {
    json j = {{"event", "rejected"}, {"reason", reason}, {"message", message}};
    j["id"] = id ? json(*id) : json(nullptr);
    send(c, j);
    std::lock_guard<std::mutex> lock(stats_mutex);
    ++stats.rejected;
  }
  void accept(std::uint64_t client, std::int64_t id, json extra = json::object()) {
    extra["event"] = "accepted";
    extra["id"] = id;
    send_to(client, extra);
  }

  // --- frames: the strategy's (side B mirrored) and the table's ---
  bool mirrored() const { return side == 'B' && bundle.map.symmetry.has_value(); }
  geometry::Pose to_table(const geometry::Pose& p) const {
    return mirrored() ? bundle.map.symmetry->mirror(p) : p;
  }
  geometry::Pose to_strategy(const geometry::Pose& p) const { return to_table(p); }

  json hello() const {
    json shapes_json = json::array();
    for (const std::string& n : shapes.names()) shapes_json.push_back(n);
    json goals_json = json::array();
    for (const map::Goal& g : bundle.map.goals) goals_json.push_back(g.name);
    return {{"event", "hello"},
            {"protocol", kProtocol},
            {"map", bundle.map.name},
            {"shapes", shapes_json},
            {"goals", goals_json},
            {"side", std::string(1, side)},
            {"symmetry", bundle.map.symmetry.has_value()},
            {"match_s", options.match_s}};
  }

  json status_json(const run::LoopStatus& s) const {
    json j = {{"event", "status"},
              {"t_s", round_ms(s.t_s)},
              {"pose", pose_json(to_strategy(s.pose))},
              {"sigma_mm", round1(s.sigma_mm)},
              {"sigma_deg", round1(degrees(s.sigma_theta_rad))},
              {"localisation", s.localisation},
              {"state", s.state},
              {"moving", s.moving},
              {"shape", s.shape},
              {"side", std::string(1, side)},
              {"match", run::to_string(s.match)},
              {"estop", s.estop},
              {"drives_stopped", s.drives_stopped},
              {"tracks", s.tracks}};
    if (options.match_s > 0) {
      j["match_left_s"] = round1(s.match == run::MatchState::running
                                     ? std::max(0.0, options.match_s - s.match_elapsed_s)
                                 : s.match == run::MatchState::over ? 0.0
                                                                    : options.match_s);
    }
    const auto g = goals.find(current_goal);
    j["goal_id"] = g != goals.end() ? json(g->second.client_id) : json(nullptr);
    return j;
  }

  // --- commands ---
  void handle_line(Connection& c, std::string_view line) {
    {
      std::lock_guard<std::mutex> lock(stats_mutex);
      ++stats.lines;
    }
    c.last_heard = Clock::now();
    if (line.empty()) return;
    const ParseResult r = parse_command(line);
    if (!r.command) {
      reject(c, r.id, "bad_command", r.error);
      return;
    }
    const Command& cmd = *r.command;
    const run::LoopStatus s = fresh_status();
    switch (cmd.kind) {
      case CommandKind::hello: {
        json h = hello();
        h["id"] = cmd.id;
        send(c, h);
        return;
      }
      case CommandKind::status: {
        json j = status_json(s);
        j["id"] = cmd.id;
        send(c, j);
        return;
      }
      case CommandKind::go:
        go(c, cmd, s);
        return;
      case CommandKind::set_shape:
        set_shape(c, cmd, s);
        return;
      case CommandKind::side:
        if (s.match == run::MatchState::running || s.match == run::MatchState::over) {
          reject(c, cmd.id, "refused", "the side is chosen before the match starts");
        } else if (cmd.side == 'B' && !bundle.map.symmetry) {
          reject(c, cmd.id, "refused", "the map declares no symmetry: side B is not defined");
        } else if (s.goal_id >= 0 || s.moving) {
          reject(c, cmd.id, "refused", "the side is chosen at rest, with no goal");
        } else if (cmd.side == side) {
          accept(c.serial, cmd.id, {{"side", std::string(1, side)}});
        } else {
          // The robot stands where it was told to start, on the other colour's side now.
          const geometry::Pose here_strategy = to_strategy(s.pose);
          side = cmd.side;
          post_simple(c, cmd, run::ServiceCommandKind::set_pose, to_table(here_strategy));
        }
        return;
      case CommandKind::set_pose:
        post_simple(c, cmd, run::ServiceCommandKind::set_pose, to_table(cmd.pose));
        return;
      case CommandKind::cancel: {
        std::int64_t goal = -1;
        if (cmd.goal_id) {
          goal = -2;  // no such goal of this client
          for (const auto& [internal, info] : goals) {
            if (info.client == c.serial && info.client_id == *cmd.goal_id) goal = internal;
          }
          if (goal == -2) {
            reject(c, cmd.id, "refused", "no goal with id " + std::to_string(*cmd.goal_id));
            return;
          }
        }
        run::ServiceCommand sc;
        sc.kind = run::ServiceCommandKind::cancel;
        sc.goal_id = goal;
        post(c, cmd, sc);
        return;
      }
      case CommandKind::stop:
        post_simple(c, cmd, run::ServiceCommandKind::stop, {});
        return;
      case CommandKind::start:
        post_simple(c, cmd, run::ServiceCommandKind::start_match, {});
        return;
      case CommandKind::estop:
        post_simple(c, cmd, run::ServiceCommandKind::estop, {});
        return;
    }
  }

  // The loop publishes its status only while a client is connected: right after the first
  // client connects, wait (a few cycles at most) for one published since.
  run::LoopStatus fresh_status() {
    run::LoopStatus s = link.status();
    for (int i = 0; i < 100 && s.cycle <= stale_cycle; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      s = link.status();
    }
    return s;
  }

  void post_simple(Connection& c, const Command& cmd, run::ServiceCommandKind kind,
                   const geometry::Pose& pose) {
    run::ServiceCommand sc;
    sc.kind = kind;
    sc.pose = pose;
    post(c, cmd, sc);
  }

  // Posts to the loop; its verdict comes back as an event with the internal id.
  bool post(Connection& c, const Command& cmd, run::ServiceCommand sc) {
    sc.id = next_internal_id++;
    if (!link.post(sc)) {
      reject(c, cmd.id, "busy", "too many commands in flight: try again");
      return false;
    }
    pending[sc.id] = Pending{c.serial, cmd.id, cmd.kind};
    return true;
  }

  // The refusals that hold whatever the command: checked here for a clear reply (the loop
  // checks again, at its own time).
  static const char* hard_refusal(const run::LoopStatus& s) {
    if (s.estop) return "the emergency stop is on";
    if (s.match == run::MatchState::over) return "the match time is over";
    if (s.drives_stopped) return "the drives are stopped";
    return nullptr;
  }

  void go(Connection& c, const Command& cmd, const run::LoopStatus& s) {
    if (const char* why = hard_refusal(s)) return reject(c, cmd.id, "refused", why);
    if (s.match == run::MatchState::waiting) {
      return reject(c, cmd.id, "refused", "the match has not started");
    }
    run::Leg leg;
    bool has_heading = true;
    if (!cmd.goal.name.empty()) {
      const map::Goal* g = bundle.map.find_goal(cmd.goal.name);
      if (g == nullptr) {
        return reject(c, cmd.id, "bad_goal", "the map has no goal '" + cmd.goal.name + "'");
      }
      leg.goal = to_table(g->pose);
      leg.goal_name = g->name;
      if (mirrored()) {
        // The mirrored goal is the map's goal there, if it has one (its precomputed NF).
        const map::Goal* image = map::find_mirror_goal(bundle.map, *g);
        leg.goal_name = image != nullptr ? image->name : "";
      }
    } else {
      has_heading = cmd.goal.heading_rad.has_value();
      leg.goal = to_table(geometry::Pose{cmd.goal.position.x, cmd.goal.position.y,
                                         cmd.goal.heading_rad.value_or(0)});
      leg.final_heading = has_heading;
    }
    leg.shape = cmd.shape.value_or(s.shape);
    leg.no_reverse = cmd.no_reverse;
    leg.ranking = cmd.ranking;
    leg.tolerance_mm = cmd.tolerance_mm.value_or(0.0);
    leg.time_limit_s = cmd.time_limit_s.value_or(0.0);
    if (shapes.find(leg.shape) == nullptr) {
      return reject(c, cmd.id, "bad_shape", "the bundle has no robot shape '" + leg.shape + "'");
    }
    const geometry::Vec2 from = s.pose.position();
    auto prepared = std::make_unique<run::PreparedLeg>();
    try {
      run::RunParams p = params;
      if (leg.tolerance_mm > 0) p.goal_tolerance_mm = leg.tolerance_mm;
      const geometry::Vec2 d = leg.goal.position() - from;
      const std::optional<double> heading = run::check_goal_feasibility(
          bundle, leg.shape, leg.goal, has_heading, std::atan2(d.y, d.x), p, "goal");
      if (heading) {
        leg.goal.theta_rad = *heading;
        leg.final_heading = true;
      }
      planning::PathPlanner& planner = *planners.at(leg.shape);
      *prepared = run::prepare_leg(bundle, shapes, leg, from, p, planner, "goal");
      // A docked goal's plan found its pre-dock pose reachable; any other needs a path to it.
      if (!prepared->dock.needed() && !planner.plan(from, leg.goal.position())) {
        return reject(c, cmd.id, "no_path",
                      "no path leads from " + run::describe_point(from) + " to " +
                          run::describe_point(leg.goal.position()) + " for shape '" + leg.shape +
                          "'");
      }
    } catch (const Error& e) {
      return reject(c, cmd.id, "infeasible", e.what());
    }
    run::ServiceCommand sc;
    sc.kind = run::ServiceCommandKind::go;
    sc.seq = next_seq++;
    sc.leg = prepared.get();
    const std::int64_t internal = next_internal_id;
    sc.goal_id = internal;
    if (!post(c, cmd, sc)) return;
    legs.push_back(OwnedLeg{sc.seq, std::move(prepared)});
    goals[internal] = GoalInfo{c.serial, cmd.id, leg, Clock::now(), 0.0};
    std::lock_guard<std::mutex> lock(stats_mutex);
    ++stats.goals;
  }

  void set_shape(Connection& c, const Command& cmd, const run::LoopStatus& s) {
    const std::string& name = *cmd.shape;
    run::ShapeRuntime* rt = shapes.find(name);
    if (rt == nullptr) {
      return reject(c, cmd.id, "bad_shape", "the bundle has no robot shape '" + name + "'");
    }
    // Where the robot stands: the new outline (with the safety margin) must fit.
    const run::Feasibility check(bundle, rt->world);
    const run::PoseFit fit = check.at(s.pose);
    if (!fit.fits()) {
      return reject(c, cmd.id, "does_not_fit",
                    "shape '" + name + "' does not fit where the robot stands " +
                        run::describe_pose(to_strategy(s.pose)) + ": " +
                        run::describe_misfit(check, fit, params.safety_margin_mm, false));
    }
    const auto g = goals.find(current_goal);
    if (s.goal_id >= 0 && g != goals.end()) {
      // Moving: the goal goes on with the new shape (its own NF and docking plan).
      run::Leg leg = g->second.leg;
      leg.shape = name;
      auto prepared = std::make_unique<run::PreparedLeg>();
      try {
        run::RunParams p = params;
        if (leg.tolerance_mm > 0) p.goal_tolerance_mm = leg.tolerance_mm;
        *prepared = run::prepare_leg(bundle, shapes, leg, s.pose.position(), p, *planners.at(name),
                                     "the current goal");
      } catch (const Error& e) {
        return reject(c, cmd.id, "infeasible", e.what());
      }
      run::ServiceCommand sc;
      sc.kind = run::ServiceCommandKind::reshape;
      sc.goal_id = current_goal;
      sc.seq = next_seq++;
      sc.leg = prepared.get();
      if (!post(c, cmd, sc)) return;
      legs.push_back(OwnedLeg{sc.seq, std::move(prepared)});
      g->second.leg = leg;
      return;
    }
    run::ServiceCommand sc;
    sc.kind = run::ServiceCommandKind::set_shape;
    sc.shape = rt;
    for (const std::string& n : shape_names) {
      if (n == name) sc.shape_name = n.c_str();
    }
    post(c, cmd, sc);
  }
  std::vector<std::string> shape_names = shapes.names();

  // --- the loop's events ---
  void drain_events() {
    run::LoopEvent e;
    while (link.take_event(e)) on_event(e);
    // Legs the loop no longer follows are freed here, in this thread.
    for (auto it = legs.begin(); it != legs.end();) {
      it = link.in_use(it->seq) ? std::next(it) : legs.erase(it);
    }
  }

  json goal_event(const char* kind, const GoalInfo& info, const run::LoopEvent& e) {
    return {{"event", kind}, {"id", info.client_id}, {"t_s", round_ms(e.t_s)}};
  }

  void on_event(const run::LoopEvent& e) {
    switch (e.kind) {
      case run::LoopEventKind::started: {
        current_goal = e.id;
        loss_reported = false;
        const auto g = goals.find(e.id);
        const auto p = pending.find(e.id);
        if (p != pending.end()) {
          accept(p->second.client, p->second.client_id);
          pending.erase(p);
        }
        if (g == goals.end()) return;
        g->second.started_t_s = e.t_s;
        json j = goal_event("started", g->second, e);
        j["goal"] = pose_json(to_strategy(g->second.leg.goal));
        j["shape"] = g->second.leg.shape;
        broadcast(j);
        return;
      }
      case run::LoopEventKind::reached:
      case run::LoopEventKind::failed: {
        const auto g = goals.find(e.id);
        if (e.id == current_goal) current_goal = -1;
        if (g == goals.end()) return;
        const bool reached = e.kind == run::LoopEventKind::reached;
        json j = goal_event(reached ? "reached" : "failed", g->second, e);
        j["time_s"] = round_ms(e.t_s - g->second.started_t_s);
        if (reached) {
          j["pose"] = pose_json(to_strategy(e.pose));
          j["error_mm"] = round1(e.value);
        } else {
          j["reason"] = run::to_string(e.reason);
          j["message"] = e.message;
        }
        broadcast(j);
        goals.erase(g);
        return;
      }
      case run::LoopEventKind::shape_set:
      case run::LoopEventKind::done:
      case run::LoopEventKind::rejected:
      case run::LoopEventKind::match_started: {
        const auto p = pending.find(e.id);
        if (e.kind == run::LoopEventKind::match_started) {
          broadcast({{"event", "match"},
                     {"state", "running"},
                     {"t_s", round_ms(e.t_s)},
                     {"match_s", options.match_s}});
        }
        if (p == pending.end()) return;
        if (e.kind == run::LoopEventKind::rejected) {
          if (Connection* c = find_client(p->second.client)) {
            reject(*c, p->second.client_id, "refused", e.message);
          }
          goals.erase(e.id);  // a goal the loop refused never started
          if (p->second.kind == CommandKind::side) side = side == 'A' ? 'B' : 'A';
        } else {
          json extra = json::object();
          if (e.kind == run::LoopEventKind::shape_set) extra["shape"] = e.message;
          if (p->second.kind == CommandKind::side) extra["side"] = std::string(1, side);
          accept(p->second.client, p->second.client_id, extra);
        }
        pending.erase(p);
        return;
      }
      case run::LoopEventKind::match_over:
        broadcast({{"event", "match"},
                   {"state", "over"},
                   {"t_s", round_ms(e.t_s)},
                   {"message", e.message}});
        return;
      case run::LoopEventKind::estop_input:
        broadcast({{"event", "estop"}, {"t_s", round_ms(e.t_s)}, {"message", e.message}});
        return;
      case run::LoopEventKind::drives_stopped:
        broadcast({{"event", "drives_stopped"}, {"t_s", round_ms(e.t_s)}, {"message", e.message}});
        return;
    }
  }

  void progress() {
    if (current_goal < 0 || options.progress_hz <= 0) return;
    // At the rate in the loop's time (simulated time may run faster than the wall clock).
    const run::LoopStatus s = link.status();
    if (s.t_s - last_progress_t_s < 1.0 / options.progress_hz - 1e-6) return;
    last_progress_t_s = s.t_s;
    const auto g = goals.find(current_goal);
    if (g == goals.end() || s.goal_id != current_goal) return;
    broadcast({{"event", "progress"},
               {"id", g->second.client_id},
               {"t_s", round_ms(s.t_s)},
               {"pose", pose_json(to_strategy(s.pose))},
               {"sigma_mm", round1(s.sigma_mm)},
               {"sigma_deg", round1(degrees(s.sigma_theta_rad))},
               {"state", s.state},
               {"speed_mm_s", round1(s.speed_mm_s)},
               {"remaining_mm", round1(s.remaining_mm)},
               {"eta_s", round1(s.eta_s)},
               {"shape", s.shape}});
  }

  // The strategy whose goal runs disconnected or fell silent.
  void watch_strategy() {
    if (current_goal < 0 || loss_reported) return;
    const auto g = goals.find(current_goal);
    if (g == goals.end()) return;
    const Connection* owner = find_client(g->second.client);
    const bool lost = owner == nullptr || owner->closing ||
                      (options.strategy_timeout_s > 0 &&
                       seconds_since(owner->last_heard) > options.strategy_timeout_s);
    if (!lost) return;
    loss_reported = true;
    run::ServiceCommand sc;
    sc.kind = run::ServiceCommandKind::strategy_lost;
    sc.id = next_internal_id++;
    sc.stop_on_loss = options.stop_on_loss;
    if (!link.post(sc)) loss_reported = false;  // full: the next turn tries again
  }

  // --- sockets ---
  void accept_clients() {
    for (;;) {
      const int fd = ::accept4(listen_fd, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
      if (fd < 0) return;
      if (clients.size() >= options.max_clients) {
        const std::string busy =
            json({{"event", "rejected"},
                  {"id", nullptr},
                  {"reason", "busy"},
                  {"message",
                   "the service already has " + std::to_string(options.max_clients) + " clients"}})
                .dump() +
            "\n";
        (void)!::write(fd, busy.data(), busy.size());
        ::close(fd);
        continue;
      }
      if (clients.empty()) stale_cycle = link.status().cycle;
      Connection& c = clients.emplace_back();
      c.fd = fd;
      c.serial = next_serial++;
      send(c, hello());
      link.set_client_connected(true);
      std::lock_guard<std::mutex> lock(stats_mutex);
      ++stats.clients;
    }
  }

  // Reads what arrived, up to a few lines' worth ahead of what is handled (a flood waits in
  // the socket: the sender is slowed, nothing is lost).
  void read_client(Connection& c) {
    char buf[4096];
    while (c.in.size() <= 8 * kMaxLineBytes) {
      const ssize_t n = ::read(c.fd, buf, sizeof buf);
      if (n == 0) {
        c.closing = true;
        break;
      }
      if (n < 0) {
        if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) c.closing = true;
        break;
      }
      c.in.append(buf, static_cast<std::size_t>(n));
    }
  }

  // Handles at most 32 lines per turn and client, so that one client's flood does not hold up
  // the others or the loop's events.
  void handle_lines(Connection& c) {
    std::size_t begin = 0;
    int handled = 0;
    while (handled < 32 && !c.closing) {
      const std::size_t nl = c.in.find('\n', begin);
      if (nl == std::string::npos) break;
      if (c.discarding) {
        c.discarding = false;
      } else {
        std::string_view line(c.in.data() + begin, nl - begin);
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        handle_line(c, line);
        ++handled;
      }
      begin = nl + 1;
    }
    c.in.erase(0, begin);
    if (c.in.size() > kMaxLineBytes && c.in.find('\n') == std::string::npos) {
      if (!c.discarding) {
        reject(c, std::nullopt, "bad_command",
               "line longer than " + std::to_string(kMaxLineBytes) + " bytes");
      }
      c.discarding = true;
      c.in.clear();
    }
  }
  static bool has_line(const Connection& c) { return c.in.find('\n') != std::string::npos; }

  void write_client(Connection& c) {
    while (!c.out.empty()) {
      const ssize_t n = ::send(c.fd, c.out.data(), c.out.size(), MSG_NOSIGNAL);
      if (n <= 0) {
        if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) c.closing = true;
        return;
      }
      c.out.erase(0, static_cast<std::size_t>(n));
    }
  }

  void run() {
    // Under the robot's real-time scheduling (the systemd unit runs nav-run at SCHED_FIFO) this
    // thread gives it up: preparing a goal can take tens of milliseconds, and at the control
    // loop's own priority it would hold the loop's core that long.
    sched_param normal{};
    normal.sched_priority = 0;
    ::pthread_setschedparam(::pthread_self(), SCHED_OTHER, &normal);
    std::vector<pollfd> fds;
    while (running.load()) {
      fds.clear();
      fds.push_back({listen_fd, POLLIN, 0});
      fds.push_back({wake_fd, POLLIN, 0});
      for (const Connection& c : clients) {
        fds.push_back({c.fd, static_cast<short>(POLLIN | (c.out.empty() ? 0 : POLLOUT)), 0});
      }
      bool pending_lines = false;
      for (const Connection& c : clients) pending_lines = pending_lines || has_line(c);
      ::poll(fds.data(), fds.size(), pending_lines ? 0 : 10);
      if (fds[0].revents & POLLIN) accept_clients();
      std::size_t i = 2;
      for (Connection& c : clients) {
        if (i < fds.size() && fds[i].fd == c.fd && (fds[i].revents & (POLLIN | POLLHUP | POLLERR)))
          read_client(c);
        handle_lines(c);
        ++i;
      }
      drain_events();
      progress();
      watch_strategy();
      for (Connection& c : clients) write_client(c);
      for (auto it = clients.begin(); it != clients.end();) {
        if (it->closing) {
          ::close(it->fd);
          it = clients.erase(it);
        } else {
          ++it;
        }
      }
      link.set_client_connected(!clients.empty());
    }
    // The loop's last events (the goal that ended with the run) still reach the clients.
    drain_events();
    for (Connection& c : clients) write_client(c);
  }
};

NavService::NavService(const map::Bundle& bundle, run::ShapeSet& shapes,
                       const run::RunParams& params, run::ServiceLink& link,
                       const Endpoint& endpoint, const ServiceOptions& options)
    : impl_(std::make_unique<Impl>(bundle, shapes, params, link, endpoint, options)) {}

NavService::~NavService() { stop(); }

void NavService::start() {
  if (impl_->running.exchange(true)) return;
  impl_->thread = std::thread([this] { impl_->run(); });
}

void NavService::stop() {
  if (!impl_->running.exchange(false)) return;
  const std::uint64_t one = 1;
  (void)!::write(impl_->wake_fd, &one, sizeof one);
  if (impl_->thread.joinable()) impl_->thread.join();
}

int NavService::port() const { return impl_->endpoint.port; }

ServiceStats NavService::stats() const {
  std::lock_guard<std::mutex> lock(impl_->stats_mutex);
  return impl_->stats;
}

}  // namespace nav::service
