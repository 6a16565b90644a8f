#include "nav/can/slcan.hpp"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

#include "fd_util.hpp"
#include "hex.hpp"
#include "nav/core/error.hpp"

namespace nav::can {
namespace {

using detail::parse_hex;

SlcanMessage malformed_line(SlcanReason reason) {
  SlcanMessage m;
  m.kind = SlcanKind::malformed;
  m.reason = slcan_reason_text(reason);
  m.reason_code = reason;
  return m;
}

}  // namespace

const char* slcan_reason_text(SlcanReason reason) {
  switch (reason) {
    case SlcanReason::too_long:
      return "SLCAN line over 64 characters";
    case SlcanReason::short_frame:
      return "SLCAN frame line too short for identifier and length";
    case SlcanReason::id_not_hex:
      return "SLCAN identifier is not hex";
    case SlcanReason::id_range:
      return "SLCAN identifier out of range";
    case SlcanReason::bad_length:
      return "SLCAN length is not a digit 0..8";
    case SlcanReason::short_data:
      return "SLCAN line has fewer data bytes than its length says";
    case SlcanReason::data_not_hex:
      return "SLCAN data is not hex";
    case SlcanReason::timestamp_not_hex:
      return "SLCAN timestamp is not hex";
    case SlcanReason::trailing:
      return "SLCAN line has trailing characters after the data";
    case SlcanReason::bad_status:
      return "SLCAN status reply is not F and two hex digits";
    case SlcanReason::unknown_reply:
      return "SLCAN reply not understood";
    case SlcanReason::unknown_command:
      return "SLCAN command not understood";
    case SlcanReason::bad_argument:
      return "SLCAN command argument malformed";
  }
  return "SLCAN input malformed";
}

SlcanMessage decode_slcan_line(std::string_view line) {
  SlcanMessage m;
  if (line.empty()) {
    m.kind = SlcanKind::ack;
    return m;
  }
  if (line[0] == '\a') {
    m.kind = SlcanKind::error;
    return m;
  }
  const char c = line[0];
  if ((c == 'z' || c == 'Z') && line.size() == 1) {
    m.kind = SlcanKind::ack;
    return m;
  }
  if (c == 't' || c == 'T' || c == 'r' || c == 'R') {
    const bool extended = c == 'T' || c == 'R';
    const bool rtr = c == 'r' || c == 'R';
    const int id_digits = extended ? 8 : 3;
    const std::size_t head = 1 + static_cast<std::size_t>(id_digits) + 1;
    if (line.size() < head) return malformed_line(SlcanReason::short_frame);
    std::uint32_t id = 0;
    if (!parse_hex(line.data() + 1, id_digits, id)) return malformed_line(SlcanReason::id_not_hex);
    if (id > (extended ? kExtendedIdMask : kStandardIdMask)) {
      return malformed_line(SlcanReason::id_range);
    }
    std::uint32_t dlc = 0;
    if (!parse_hex(line.data() + 1 + id_digits, 1, dlc) || dlc > kMaxDlc) {
      return malformed_line(SlcanReason::bad_length);
    }
    CanFrame f;
    f.id = id;
    f.extended = extended;
    f.rtr = rtr;
    f.dlc = static_cast<std::uint8_t>(dlc);
    std::size_t pos = head;
    if (!rtr) {
      if (line.size() < pos + 2 * dlc) return malformed_line(SlcanReason::short_data);
      for (std::uint32_t i = 0; i < dlc; ++i) {
        std::uint32_t b = 0;
        if (!parse_hex(line.data() + pos, 2, b)) return malformed_line(SlcanReason::data_not_hex);
        f.data[i] = static_cast<std::uint8_t>(b);
        pos += 2;
      }
    }
    const std::size_t rest = line.size() - pos;
    if (rest == 4) {
      std::uint32_t ts = 0;
      if (!parse_hex(line.data() + pos, 4, ts))
        return malformed_line(SlcanReason::timestamp_not_hex);
      m.has_timestamp = true;
      m.timestamp_ms = static_cast<std::uint16_t>(ts);
    } else if (rest != 0) {
      return malformed_line(SlcanReason::trailing);
    }
    m.kind = SlcanKind::frame;
    m.frame = f;
    return m;
  }
  if (c == 'F') {
    std::uint32_t flags = 0;
    if (line.size() != 3 || !parse_hex(line.data() + 1, 2, flags)) {
      return malformed_line(SlcanReason::bad_status);
    }
    m.kind = SlcanKind::status;
    m.status = static_cast<std::uint8_t>(flags);
    return m;
  }
  if (c == 'V' || c == 'v' || c == 'N') {
    m.kind = SlcanKind::other;
    return m;
  }
  return malformed_line(SlcanReason::unknown_reply);
}

std::size_t encode_slcan_frame(const CanFrame& frame, char* out) {
  if (!is_valid(frame)) return 0;
  std::size_t n = 0;
  out[n++] = frame.rtr ? (frame.extended ? 'R' : 'r') : (frame.extended ? 'T' : 't');
  const int id_digits = frame.extended ? 8 : 3;
  for (int i = id_digits - 1; i >= 0; --i) out[n++] = detail::hex_digit(frame.id >> (4 * i));
  out[n++] = static_cast<char>('0' + frame.dlc);
  if (!frame.rtr) {
    for (std::size_t i = 0; i < frame.dlc; ++i) {
      out[n++] = detail::hex_digit(frame.data[i] >> 4);
      out[n++] = detail::hex_digit(frame.data[i]);
    }
  }
  out[n++] = '\r';
  return n;
}

int slcan_bitrate_code(std::uint32_t bitrate) {
  constexpr std::array<std::uint32_t, 9> rates{10000,  20000,  50000,  100000, 125000,
                                               250000, 500000, 800000, 1000000};
  for (std::size_t i = 0; i < rates.size(); ++i) {
    if (rates[i] == bitrate) return static_cast<int>(i);
  }
  return -1;
}

namespace {

class SlcanBus final : public Bus {
 public:
  SlcanBus(int fd, std::string name) : fd_(fd), name_(std::move(name)) {}

  // Set-up only: blocking-ish writes of the init commands (the tty is non-blocking, so a stuck
  // adapter cannot hang start-up; a short write is an error).
  void write_command(const char* cmd) {
    const std::size_t n = std::strlen(cmd);
    const ssize_t w = ::write(fd_.get(), cmd, n);
    if (w != static_cast<ssize_t>(n)) {
      throw Error(name_ + ": cannot write SLCAN command '" + std::string(cmd, n - 1) +
                  "': " + (w < 0 ? std::strerror(errno) : "short write"));
    }
  }

  SendStatus try_send(const CanFrame& frame) noexcept override {
    if (lost_) return SendStatus::io_error;
    if (!flush_pending()) return SendStatus::would_block;
    char buf[32];
    const std::size_t n = encode_slcan_frame(frame, buf);
    if (n == 0) return SendStatus::invalid;
    const ssize_t w = ::write(fd_.get(), buf, n);
    if (w < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) return SendStatus::would_block;
      lost_ = true;
      return SendStatus::io_error;
    }
    if (static_cast<std::size_t>(w) < n) {
      // Keep the tail: a half-written line would corrupt the next one.
      pending_length_ = n - static_cast<std::size_t>(w);
      std::memcpy(pending_.data(), buf + w, pending_length_);
    }
    return SendStatus::ok;
  }

  void poll(Duration timeout, RxBatch& out) noexcept override {
    out.clear();
    if (lost_) {
      if (!lost_reported_) out.push_event(BusEventKind::device_lost, 0, MonoClock::now());
      lost_reported_ = true;
      return;
    }
    flush_pending();
    drain_queue(out);
    if (out.frame_count == 0 && out.event_count == 0) {
      const short revents = detail::wait_readable(fd_.get(), timeout);
      if ((revents & (POLLHUP | POLLERR | POLLNVAL)) != 0 && (revents & POLLIN) == 0) {
        lost_ = true;
        lost_reported_ = true;
        out.push_event(BusEventKind::device_lost, 0, MonoClock::now());
        return;
      }
    }
    read_available(out);
    drain_queue(out);
  }

  int fd() const noexcept override { return fd_.get(); }
  const std::string& name() const noexcept override { return name_; }

 private:
  bool flush_pending() {
    if (pending_length_ == 0) return true;
    const ssize_t w = ::write(fd_.get(), pending_.data(), pending_length_);
    if (w <= 0) return false;
    const auto written = static_cast<std::size_t>(w);
    std::memmove(pending_.data(), pending_.data() + written, pending_length_ - written);
    pending_length_ -= written;
    return pending_length_ == 0;
  }

  void read_available(RxBatch& out) {
    char buf[256];
    // Stop while the queue still has room for a whole buffer of minimal (5-byte) frames.
    while (queue_count_ + sizeof buf / 5 + 1 < queue_.size()) {
      const ssize_t r = ::read(fd_.get(), buf, sizeof buf);
      if (r < 0) {
        if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return;
        lost_ = true;
        lost_reported_ = true;
        out.push_event(BusEventKind::device_lost, static_cast<std::uint32_t>(errno),
                       MonoClock::now());
        return;
      }
      if (r == 0) {
        // A raw tty with VMIN=0 reads 0 both when idle and after a hang-up: ask poll which.
        if ((detail::wait_readable(fd_.get(), Duration::zero()) & POLLHUP) != 0) {
          lost_ = true;
          lost_reported_ = true;
          out.push_event(BusEventKind::device_lost, 0, MonoClock::now());
        }
        return;
      }
      const MonoTime now = MonoClock::now();
      splitter_.feed(buf, static_cast<std::size_t>(r), [&](std::string_view line, bool too_long) {
        if (too_long) {
          out.push_event(BusEventKind::malformed_input,
                         malformed::slcan_base + static_cast<std::uint32_t>(SlcanReason::too_long),
                         now);
          return;
        }
        const SlcanMessage m = decode_slcan_line(line);
        switch (m.kind) {
          case SlcanKind::frame: {
            CanFrame f = m.frame;
            f.time = now;
            queue_[(queue_head_ + queue_count_) % queue_.size()] = f;
            ++queue_count_;
            break;
          }
          case SlcanKind::error:
            out.push_event(BusEventKind::adapter_error, 0, now);
            break;
          case SlcanKind::status:
            out.push_event(BusEventKind::adapter_status, m.status, now);
            if ((m.status & SlcanStatus::error_passive) != 0) {
              out.push_event(BusEventKind::error_passive, m.status, now);
            } else if ((m.status & SlcanStatus::error_warning) != 0) {
              out.push_event(BusEventKind::error_warning, m.status, now);
            }
            if ((m.status & SlcanStatus::data_overrun) != 0) {
              out.push_event(BusEventKind::rx_overflow, 0, now);
            }
            break;
          case SlcanKind::malformed:
            out.push_event(BusEventKind::malformed_input,
                           malformed::slcan_base + static_cast<std::uint32_t>(m.reason_code), now);
            break;
          case SlcanKind::ack:
          case SlcanKind::other:
            break;
        }
      });
    }
  }

  void drain_queue(RxBatch& out) {
    while (queue_count_ > 0 && !out.full()) {
      out.push_frame(queue_[queue_head_]);
      queue_head_ = (queue_head_ + 1) % queue_.size();
      --queue_count_;
    }
  }

  detail::UniqueFd fd_;
  std::string name_;
  SlcanLineSplitter splitter_;
  std::array<CanFrame, 512> queue_{};
  std::size_t queue_head_ = 0;
  std::size_t queue_count_ = 0;
  std::array<char, 32> pending_{};
  std::size_t pending_length_ = 0;
  bool lost_ = false;
  bool lost_reported_ = false;
};

speed_t baud_constant(std::uint32_t baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 500000:
      return B500000;
    case 921600:
      return B921600;
    case 1000000:
      return B1000000;
    case 2000000:
      return B2000000;
    case 3000000:
      return B3000000;
    default:
      return 0;
  }
}

std::unique_ptr<Bus> make_bus(int fd, const SlcanOptions& options) {
  auto bus = std::make_unique<SlcanBus>(fd, options.name);
  if (options.configure_adapter) {
    const int code = slcan_bitrate_code(options.bitrate);
    if (code < 0) {
      throw Error("slcan:" + options.tty + ": CAN bit rate " + std::to_string(options.bitrate) +
                  " has no SLCAN S code (10000, 20000, 50000, 100000, 125000, 250000, 500000, "
                  "800000 or 1000000)");
    }
    // Close first: an adapter left open by a crashed run rejects S while open.
    bus->write_command("C\r");
    const char s_cmd[4] = {'S', static_cast<char>('0' + code), '\r', '\0'};
    bus->write_command(s_cmd);
    bus->write_command("O\r");
  }
  return bus;
}

}  // namespace

std::unique_ptr<Bus> make_slcan_on_fd(int fd, const SlcanOptions& options) {
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags | O_NONBLOCK) < 0) {
    ::close(fd);
    throw Error("slcan: cannot make the descriptor non-blocking: " +
                std::string(std::strerror(errno)));
  }
  return make_bus(fd, options);
}

int open_raw_tty(const SlcanOptions& options) {
  const speed_t speed = baud_constant(options.tty_baud);
  if (speed == 0) {
    throw Error("slcan:" + options.tty + ": unsupported tty baud rate " +
                std::to_string(options.tty_baud));
  }
  const int fd = ::open(options.tty.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    throw Error("slcan:" + options.tty + ": cannot open: " + std::strerror(errno));
  }
  termios tio{};
  if (::tcgetattr(fd, &tio) != 0) {
    const int e = errno;
    ::close(fd);
    throw Error("slcan:" + options.tty + ": not a terminal: " + std::strerror(e));
  }
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  ::cfsetispeed(&tio, speed);
  ::cfsetospeed(&tio, speed);
  if (::tcsetattr(fd, TCSANOW, &tio) != 0) {
    const int e = errno;
    ::close(fd);
    throw Error("slcan:" + options.tty + ": cannot set raw mode: " + std::strerror(e));
  }
  ::tcflush(fd, TCIOFLUSH);
  return fd;
}

std::unique_ptr<Bus> open_slcan(const SlcanOptions& options) {
  return make_bus(open_raw_tty(options), options);
}

}  // namespace nav::can
