#include "nav/can/cannelloni.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

#include "fd_util.hpp"
#include "nav/core/error.hpp"

namespace nav::can {
namespace {

constexpr std::uint32_t kEffFlag = 0x80000000U;
constexpr std::uint32_t kRtrFlag = 0x40000000U;
constexpr std::uint32_t kErrFlag = 0x20000000U;
constexpr std::uint8_t kFdFlag = 0x80;

void put_be32(std::uint8_t* p, std::uint32_t v) {
  p[0] = static_cast<std::uint8_t>(v >> 24);
  p[1] = static_cast<std::uint8_t>(v >> 16);
  p[2] = static_cast<std::uint8_t>(v >> 8);
  p[3] = static_cast<std::uint8_t>(v);
}

std::uint32_t get_be32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}

}  // namespace

const char* to_string(CannelloniStatus status) {
  switch (status) {
    case CannelloniStatus::ok:
      return "ok";
    case CannelloniStatus::too_short:
      return "datagram shorter than the 5-byte header";
    case CannelloniStatus::bad_version:
      return "version is not 2";
    case CannelloniStatus::bad_op_code:
      return "op code is not DATA";
    case CannelloniStatus::truncated_header:
      return "frame header runs past the datagram";
    case CannelloniStatus::truncated_data:
      return "frame data runs past the datagram";
    case CannelloniStatus::bad_length:
      return "classic frame longer than 8 bytes";
    case CannelloniStatus::fd_unsupported:
      return "CAN FD frame (classic CAN only)";
    case CannelloniStatus::trailing_bytes:
      return "bytes after the last frame";
    case CannelloniStatus::too_many_frames:
      return "more frames than the receive buffer holds";
    case CannelloniStatus::error_frame:
      return "error frame";
    case CannelloniStatus::too_large:
      return "datagram larger than 2048 bytes";
  }
  return "?";
}

std::uint32_t linux_can_id(const CanFrame& frame) {
  std::uint32_t id = frame.id & (frame.extended ? kExtendedIdMask : kStandardIdMask);
  if (frame.extended) id |= kEffFlag;
  if (frame.rtr) id |= kRtrFlag;
  return id;
}

std::size_t encode_cannelloni(std::span<const CanFrame> frames, std::uint8_t sequence,
                              std::span<std::uint8_t> out) {
  if (out.size() < kCannelloniHeaderSize || frames.size() > 0xFFFF) return 0;
  std::size_t n = kCannelloniHeaderSize;
  for (const CanFrame& f : frames) {
    if (!is_valid(f)) return 0;
    const std::size_t data = f.rtr ? 0 : f.dlc;
    if (n + 5 + data > out.size()) return 0;
    put_be32(&out[n], linux_can_id(f));
    out[n + 4] = f.dlc;
    n += 5;
    for (std::size_t i = 0; i < data; ++i) out[n++] = f.data[i];
  }
  out[0] = kCannelloniVersion;
  out[1] = kCannelloniOpData;
  out[2] = sequence;
  out[3] = static_cast<std::uint8_t>(frames.size() >> 8);
  out[4] = static_cast<std::uint8_t>(frames.size());
  return n;
}

CannelloniDecoded decode_cannelloni(std::span<const std::uint8_t> d, std::span<CanFrame> frames,
                                    MonoTime time) {
  CannelloniDecoded r;
  if (d.size() < kCannelloniHeaderSize) {
    r.status = CannelloniStatus::too_short;
    return r;
  }
  if (d[0] != kCannelloniVersion) {
    r.status = CannelloniStatus::bad_version;
    return r;
  }
  if (d[1] != kCannelloniOpData) {
    r.status = CannelloniStatus::bad_op_code;
    return r;
  }
  r.sequence = d[2];
  const std::size_t count = (std::size_t{d[3]} << 8) | d[4];
  std::size_t pos = kCannelloniHeaderSize;
  for (std::size_t i = 0; i < count; ++i) {
    if (pos + 5 > d.size()) {
      r.status = CannelloniStatus::truncated_header;
      return r;
    }
    const std::uint32_t raw_id = get_be32(&d[pos]);
    const std::uint8_t len = d[pos + 4];
    pos += 5;
    if ((len & kFdFlag) != 0) {
      r.status = CannelloniStatus::fd_unsupported;
      return r;
    }
    if (len > kMaxDlc) {
      r.status = CannelloniStatus::bad_length;
      return r;
    }
    const bool rtr = (raw_id & kRtrFlag) != 0;
    const std::size_t data = rtr ? 0 : len;
    if (pos + data > d.size()) {
      r.status = CannelloniStatus::truncated_data;
      return r;
    }
    if ((raw_id & kErrFlag) != 0) {
      ++r.error_frame_count;
      r.last_error_class = raw_id & kExtendedIdMask;
      pos += data;
      continue;
    }
    if (r.frame_count == frames.size()) {
      r.status = CannelloniStatus::too_many_frames;
      return r;
    }
    CanFrame& f = frames[r.frame_count++];
    f = CanFrame{};
    f.extended = (raw_id & kEffFlag) != 0;
    f.id = raw_id & (f.extended ? kExtendedIdMask : kStandardIdMask);
    f.rtr = rtr;
    f.dlc = len;
    f.time = time;
    for (std::size_t k = 0; k < data; ++k) f.data[k] = d[pos + k];
    pos += data;
  }
  if (pos != d.size()) r.status = CannelloniStatus::trailing_bytes;
  return r;
}

namespace {

class UdpBus final : public Bus {
 public:
  UdpBus(detail::UniqueFd fd, sockaddr_in remote, std::string name)
      : fd_(std::move(fd)), remote_(remote), name_(std::move(name)) {}

  SendStatus try_send(const CanFrame& frame) noexcept override {
    std::array<std::uint8_t, 32> buf{};
    const std::size_t n = encode_cannelloni(std::span<const CanFrame>(&frame, 1), sequence_, buf);
    if (n == 0) return SendStatus::invalid;
    const ssize_t w = ::sendto(fd_.get(), buf.data(), n, MSG_DONTWAIT,
                               reinterpret_cast<const sockaddr*>(&remote_), sizeof remote_);
    if (w < 0) {
      // ECONNREFUSED: an ICMP port-unreachable from an earlier datagram (peer not up yet);
      // UDP stays usable, so it is transient like a full queue.
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS || errno == ECONNREFUSED ||
          errno == EINTR) {
        return SendStatus::would_block;
      }
      if (errno == ENETDOWN || errno == ENETUNREACH || errno == EHOSTUNREACH) {
        return SendStatus::bus_off;
      }
      return SendStatus::io_error;
    }
    ++sequence_;
    return SendStatus::ok;
  }

  void poll(Duration timeout, RxBatch& out) noexcept override {
    out.clear();
    drain_queue(out);
    if (out.frame_count == 0) detail::wait_readable(fd_.get(), timeout);
    std::array<std::uint8_t, kCannelloniMaxDatagram> buf{};
    // Leave room for a datagram's three events (malformed, gap, error frame).
    while (queue_count_ == 0 && !out.full()) {
      if (out.event_count + 3 > RxBatch::kMaxEvents) {
        out.more = true;
        break;
      }
      sockaddr_in from{};
      socklen_t from_len = sizeof from;
      // MSG_TRUNC: the datagram's real length, so a too-large one is told from a truncated one.
      const ssize_t r = ::recvfrom(fd_.get(), buf.data(), buf.size(), MSG_DONTWAIT | MSG_TRUNC,
                                   reinterpret_cast<sockaddr*>(&from), &from_len);
      if (r < 0) break;  // EAGAIN, or a stale ICMP error: nothing to read now
      const MonoTime now = MonoClock::now();
      if (from.sin_addr.s_addr != remote_.sin_addr.s_addr) {
        out.push_event(BusEventKind::malformed_input, malformed::udp_foreign_sender, now);
        continue;
      }
      if (static_cast<std::size_t>(r) > buf.size()) {
        out.push_event(BusEventKind::malformed_input,
                       static_cast<std::uint32_t>(CannelloniStatus::too_large), now);
        continue;
      }
      const CannelloniDecoded d = decode_cannelloni(
          std::span<const std::uint8_t>(buf.data(), static_cast<std::size_t>(r)), queue_, now);
      if (d.status != CannelloniStatus::ok) {
        out.push_event(BusEventKind::malformed_input, static_cast<std::uint32_t>(d.status), now);
        continue;
      }
      // The sender numbers its datagrams: a jump forward means some were lost on the way
      // (0 or a number at or behind the last one: a sender restart or a duplicate, not a gap).
      if (has_sequence_) {
        const auto ahead = static_cast<std::uint8_t>(d.sequence - last_sequence_);
        if (d.sequence == 0 && ahead != 1) {
          last_sequence_ = 0;  // the sender restarted
        } else if (ahead >= 1 && ahead < 128) {
          if (ahead > 1) out.push_event(BusEventKind::sequence_gap, ahead - 1U, now);
          last_sequence_ = d.sequence;
        }
      } else {
        has_sequence_ = true;
        last_sequence_ = d.sequence;
      }
      if (d.error_frame_count > 0) {
        out.push_event(BusEventKind::error_frame, d.last_error_class, now);
      }
      queue_head_ = 0;
      queue_count_ = d.frame_count;
      drain_queue(out);
    }
  }

  int fd() const noexcept override { return fd_.get(); }
  const std::string& name() const noexcept override { return name_; }

 private:
  void drain_queue(RxBatch& out) {
    while (queue_count_ > 0 && !out.full()) {
      out.push_frame(queue_[queue_head_++]);
      --queue_count_;
    }
  }

  detail::UniqueFd fd_;
  sockaddr_in remote_{};
  std::string name_;
  std::uint8_t sequence_ = 0;
  bool has_sequence_ = false;
  std::uint8_t last_sequence_ = 0;
  // A datagram of up to ~1500 bytes holds at most ~300 empty frames.
  std::array<CanFrame, 512> queue_{};
  std::size_t queue_head_ = 0;
  std::size_t queue_count_ = 0;
};

}  // namespace

std::unique_ptr<Bus> open_udp(const UdpOptions& options) {
  const std::string where =
      "udp:" + options.remote_host + ":" + std::to_string(options.remote_port);
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* result = nullptr;
  const int gai = ::getaddrinfo(options.remote_host.c_str(), nullptr, &hints, &result);
  if (gai != 0 || result == nullptr) {
    throw Error(where + ": cannot resolve host '" + options.remote_host +
                "': " + ::gai_strerror(gai));
  }
  sockaddr_in remote{};
  std::memcpy(&remote, result->ai_addr, sizeof remote);
  ::freeaddrinfo(result);
  remote.sin_port = htons(options.remote_port);

  detail::UniqueFd fd(::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
  if (fd.get() < 0) throw Error(where + ": socket failed: " + std::strerror(errno));
  sockaddr_in local{};
  local.sin_family = AF_INET;
  local.sin_port = htons(options.local_port);
  // Talking to ourselves: stay on loopback so nothing is exposed on the network.
  const bool loopback = (ntohl(remote.sin_addr.s_addr) >> 24) == 127;
  local.sin_addr.s_addr = loopback ? remote.sin_addr.s_addr : htonl(INADDR_ANY);
  if (::bind(fd.get(), reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
    throw Error(where + ": cannot bind local port " + std::to_string(options.local_port) + ": " +
                std::strerror(errno));
  }
  return std::make_unique<UdpBus>(std::move(fd), remote, options.name);
}

}  // namespace nav::can
