#include "nav/sensing/udp.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "nav/core/error.hpp"

namespace nav::sensing {

namespace {

sockaddr_in address(const std::string& host, int port, const char* what) {
  if (port < 0 || port > 65535) {
    throw Error(std::string(what) + ": port must be 0..65535, got " + std::to_string(port));
  }
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::inet_pton(AF_INET, host.c_str(), &a.sin_addr) != 1) {
    throw Error(std::string(what) + ": '" + host + "' is not an IPv4 address");
  }
  return a;
}

int udp_socket(const char* what) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) throw Error(std::string(what) + ": socket: " + std::strerror(errno));
  return fd;
}

}  // namespace

UdpReceiver::UdpReceiver(int port, const std::string& host) {
  const sockaddr_in a = address(host, port, "sensors udp");
  fd_ = udp_socket("sensors udp");
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    throw Error("sensors udp: cannot bind " + host + ":" + std::to_string(port) + ": " +
                std::strerror(e));
  }
  sockaddr_in bound{};
  socklen_t len = sizeof bound;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&bound), &len);
  port_ = ntohs(bound.sin_port);
}

UdpReceiver::~UdpReceiver() {
  if (fd_ >= 0) ::close(fd_);
}

std::size_t UdpReceiver::drain(std::span<Message> out, double receive_s) noexcept {
  std::size_t n = 0;
  // Bounded: at most out.size() datagrams, good or bad, per call.
  for (std::size_t reads = 0; reads < out.size(); ++reads) {
    const ssize_t got = ::recv(fd_, buffer_, sizeof buffer_, MSG_DONTWAIT | MSG_TRUNC);
    if (got < 0) {
      if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) ++stats_.receive_errors;
      break;
    }
    ++stats_.datagrams;
    JsonParseResult r;
    if (static_cast<std::size_t>(got) > kMaxDatagram) {
      r = {JsonError::too_long, kMaxDatagram};
    } else {
      r = parse_json_message(buffer_, static_cast<std::size_t>(got), receive_s, out[n]);
    }
    if (r.ok()) {
      ++stats_.messages;
      ++n;
    } else {
      if (stats_.malformed == 0) stats_.first_error = r;
      stats_.last_error = r;
      ++stats_.malformed;
    }
  }
  return n;
}

UdpSender::UdpSender(int port, const std::string& host) {
  const sockaddr_in a = address(host, port, "sensors udp sender");
  fd_ = udp_socket("sensors udp sender");
  if (::connect(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    throw Error("sensors udp sender: cannot connect to " + host + ":" + std::to_string(port) +
                ": " + std::strerror(e));
  }
}

UdpSender::~UdpSender() {
  if (fd_ >= 0) ::close(fd_);
}

bool UdpSender::send(const Message& message) noexcept {
  const std::size_t n = format_json_message(message, buffer_, sizeof buffer_);
  return n > 0 && send_bytes(buffer_, n);
}

bool UdpSender::send_bytes(const char* data, std::size_t size) noexcept {
  return ::send(fd_, data, size, MSG_DONTWAIT | MSG_NOSIGNAL) == static_cast<ssize_t>(size);
}

}  // namespace nav::sensing
