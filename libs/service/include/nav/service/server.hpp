#pragma once
// The navigation service (nav-run --serve, docs/service.md): a thread that listens on a TCP port
// of 127.0.0.1 or a Unix socket, reads the strategy's commands (one JSON object per line,
// nav/service/protocol.hpp), checks and prepares goals (feasibility, docking plan, NF: all the
// allocating work, here and never in the control cycle), hands them to the run loop through a
// run::ServiceLink and writes the loop's events back, with progress at 10 Hz while a goal runs.
// It mirrors coordinates for the team side B (the loop works in table coordinates).

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "nav/geometry/vec2.hpp"
#include "nav/map/bundle.hpp"
#include "nav/run/params.hpp"
#include "nav/run/service_link.hpp"

namespace nav::run {
class ShapeSet;
}

namespace nav::service {

struct Endpoint {
  enum class Kind { tcp, unix_socket } kind = Kind::tcp;
  std::string host = "127.0.0.1";
  int port = 0;
  std::string path;
  std::string describe() const;  ///< "127.0.0.1:5555" or "unix:/run/nav.sock"
};
/// "PORT", "HOST:PORT" (a numeric IPv4 address), "unix:PATH" or a path with a '/'. Throws
/// nav::Error.
Endpoint parse_endpoint(const std::string& text);

struct ServiceOptions {
  /// > 0: a strategy (the client whose goal is running) silent this long counts as lost.
  double strategy_timeout_s = 0.0;
  /// What a lost strategy means for its goal: stop (true) or let it finish.
  bool stop_on_loss = true;
  /// The colour: 'B' mirrors every pose between the strategy and the table across the map's
  /// symmetry (a map without one refuses side B).
  char side = 'A';
  double match_s = 0.0;  ///< for the hello and status replies
  double progress_hz = 10.0;
  std::size_t max_clients = 4;
  std::size_t max_output_bytes = 1 << 20;  ///< a client that reads nothing is dropped past this
};

struct ServiceStats {
  std::uint64_t clients = 0, lines = 0, rejected = 0, goals = 0, dropped_clients = 0;
};

class NavService {
 public:
  /// Binds the endpoint (throws nav::Error when it cannot: before the robot moves). The
  /// bundle, shapes, params and link must outlive the service.
  NavService(const map::Bundle& bundle, run::ShapeSet& shapes, const run::RunParams& params,
             run::ServiceLink& link, const Endpoint& endpoint, const ServiceOptions& options);
  ~NavService();
  NavService(const NavService&) = delete;
  NavService& operator=(const NavService&) = delete;

  /// Starts the service thread.
  void start();
  /// Stops it (joins); the loop's last events are written first.
  void stop();
  /// The port bound (an ephemeral one when the endpoint asked for port 0).
  int port() const;
  ServiceStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace nav::service
