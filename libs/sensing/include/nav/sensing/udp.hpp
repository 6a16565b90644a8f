#pragma once
// The local UDP endpoint for sensor processes on the same computer (a lidar or camera
// pipeline): one JSON message per datagram (nav/sensing/json_codec.hpp). The receiver binds
// 127.0.0.1:PORT, non-blocking; its fd goes into the event loop, and drain() reads at most
// max_per_drain datagrams per cycle into a fixed buffer and parses them there (no allocation,
// no exceptions). Malformed datagrams are counted with the first and the latest reason, never
// fatal.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "nav/sensing/json_codec.hpp"
#include "nav/sensing/messages.hpp"

namespace nav::sensing {

/// Largest datagram accepted (a full robots message is under 400 bytes).
inline constexpr std::size_t kMaxDatagram = 2048;

struct UdpStats {
  std::uint64_t datagrams = 0;
  std::uint64_t messages = 0;   ///< parsed and returned
  std::uint64_t malformed = 0;  ///< counted, dropped
  std::uint64_t receive_errors = 0;
  JsonParseResult first_error;  ///< of the first malformed datagram
  JsonParseResult last_error;
};

class UdpReceiver {
 public:
  /// Binds `host` (an IPv4 literal, 127.0.0.1 by default) : `port` (0: any free port, see
  /// port()). Throws nav::Error when the socket cannot be made or bound (setup, not the cycle).
  explicit UdpReceiver(int port, const std::string& host = "127.0.0.1");
  ~UdpReceiver();
  UdpReceiver(const UdpReceiver&) = delete;
  UdpReceiver& operator=(const UdpReceiver&) = delete;

  int fd() const noexcept { return fd_; }
  int port() const noexcept { return port_; }

  /// Reads up to out.size() datagrams without blocking, parses them (receive_s: the monotonic
  /// time now, for messages that give their age), writes the good ones to `out` in arrival
  /// order and returns how many. Datagrams beyond out.size() wait for the next call.
  std::size_t drain(std::span<Message> out, double receive_s) noexcept;

  const UdpStats& stats() const noexcept { return stats_; }

 private:
  int fd_ = -1;
  int port_ = 0;
  char buffer_[kMaxDatagram + 1];
  UdpStats stats_;
};

/// The sending side, for nav-sim's simulated sensors and tests: a non-blocking socket
/// connected to host:port. Throws nav::Error on setup failure; send() never throws.
class UdpSender {
 public:
  UdpSender(int port, const std::string& host = "127.0.0.1");
  ~UdpSender();
  UdpSender(const UdpSender&) = delete;
  UdpSender& operator=(const UdpSender&) = delete;

  /// Formats and sends one message; false when it could not be sent (buffer full, no
  /// listener: ECONNREFUSED is reported by a later send on a connected UDP socket).
  bool send(const Message& message) noexcept;
  /// Sends raw bytes as one datagram (tests: malformed input).
  bool send_bytes(const char* data, std::size_t size) noexcept;

 private:
  int fd_ = -1;
  char buffer_[kMaxDatagram];
};

}  // namespace nav::sensing
