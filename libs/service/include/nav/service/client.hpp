#pragma once
// A client of the navigation service (nav-cmd, the end-to-end tests): connects to the endpoint,
// sends one JSON object per line and reads the service's lines, with a timeout.

#include <optional>
#include <string>

#include "nav/service/server.hpp"

namespace nav::service {

class Client {
 public:
  /// Connects (throws nav::Error naming the endpoint when nothing listens there).
  explicit Client(const Endpoint& endpoint);
  ~Client();
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  /// Sends `line` and a newline (throws nav::Error when the service has gone).
  void send_line(const std::string& line);
  /// The next line from the service (without its newline); none when timeout_s passed first
  /// (< 0: wait for ever) or the service closed the connection (then closed() is true).
  std::optional<std::string> read_line(double timeout_s);
  bool closed() const { return closed_; }
  /// Closes the connection (a strategy that disconnects).
  void close();

 private:
  int fd_ = -1;
  std::string buffer_;
  bool closed_ = false;
};

}  // namespace nav::service
