#include "nav/can/slcan_adapter.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "fd_util.hpp"
#include "hex.hpp"

namespace nav::can {
namespace {

SlcanCommandResult reply(const char* text) {
  SlcanCommandResult r;
  r.reply_length = std::strlen(text);
  std::memcpy(r.reply, text, r.reply_length);
  return r;
}
SlcanCommandResult ok() { return reply("\r"); }
SlcanCommandResult refused() { return reply("\a"); }
SlcanCommandResult bad(SlcanReason reason) {
  SlcanCommandResult r = refused();
  r.malformed = true;
  r.reason = reason;
  return r;
}

bool all_hex(std::string_view s) {
  for (const char c : s) {
    if (detail::hex_value(c) < 0) return false;
  }
  return true;
}

}  // namespace

SlcanCommandResult SlcanAdapterState::handle(std::string_view line) noexcept {
  // A bare CR (slcand sends a few to empty the adapter's buffer) is no command: no answer.
  if (line.empty()) return SlcanCommandResult{};
  const char c = line[0];
  const std::string_view arg = line.substr(1);
  switch (c) {
    case 'S':
      if (arg.size() != 1 || arg[0] < '0' || arg[0] > '8') return bad(SlcanReason::bad_argument);
      if (open_) return refused();  // the bit rate only changes while closed
      bitrate_code_ = arg[0] - '0';
      return ok();
    case 's':
      if (arg.size() != 4 || !all_hex(arg)) return bad(SlcanReason::bad_argument);
      if (open_) return refused();
      bitrate_code_ = -1;
      return ok();
    case 'O':
    case 'L':
      if (!arg.empty()) return bad(SlcanReason::bad_argument);
      if (open_) return refused();
      open_ = true;
      listen_only_ = c == 'L';
      return ok();
    case 'C':
      if (!arg.empty()) return bad(SlcanReason::bad_argument);
      open_ = false;
      listen_only_ = false;
      return ok();
    case 't':
    case 'T':
    case 'r':
    case 'R': {
      const SlcanMessage m = decode_slcan_line(line);
      if (m.kind != SlcanKind::frame) return bad(m.reason_code);
      if (m.has_timestamp) return bad(SlcanReason::trailing);  // hosts send no stamps
      if (!open_ || listen_only_) return refused();
      SlcanCommandResult r = reply(c == 't' || c == 'r' ? "z\r" : "Z\r");
      r.transmit = true;
      r.frame = m.frame;
      return r;
    }
    case 'F':
      if (!arg.empty()) return bad(SlcanReason::bad_argument);
      if (!open_) return refused();
      return reply("F00\r");  // no error flags: the simulated bus never errs
    case 'V': {
      if (!arg.empty()) return bad(SlcanReason::bad_argument);
      SlcanCommandResult r;
      r.reply[0] = 'V';
      std::memcpy(r.reply + 1, identity_.version, 4);
      r.reply[5] = '\r';
      r.reply_length = 6;
      return r;
    }
    case 'N': {
      if (!arg.empty()) return bad(SlcanReason::bad_argument);
      SlcanCommandResult r;
      r.reply[0] = 'N';
      std::memcpy(r.reply + 1, identity_.serial, 4);
      r.reply[5] = '\r';
      r.reply_length = 6;
      return r;
    }
    case 'Z':
      if (arg.size() != 1 || (arg[0] != '0' && arg[0] != '1')) {
        return bad(SlcanReason::bad_argument);
      }
      if (open_) return refused();
      timestamps_ = arg[0] == '1';
      return ok();
    case 'M':
    case 'm':
      // Acceptance code and mask: accepted while closed; every frame is still forwarded.
      if (arg.size() != 8 || !all_hex(arg)) return bad(SlcanReason::bad_argument);
      if (open_) return refused();
      return ok();
    case 'X':
      if (arg.size() != 1 || (arg[0] != '0' && arg[0] != '1')) {
        return bad(SlcanReason::bad_argument);
      }
      return ok();
    case 'P':
    case 'A':
      return refused();  // polling needs auto-poll off; this adapter always forwards at once
    default:
      return bad(SlcanReason::unknown_command);
  }
}

std::size_t SlcanAdapterState::encode_for_host(const CanFrame& frame, MonoTime now,
                                               char* out) const noexcept {
  if (!open_) return 0;
  std::size_t n = encode_slcan_frame(frame, out);
  if (n == 0 || !timestamps_) return n;
  // Z1: milliseconds 0..59999 before the CR, as the CANUSB counts them.
  const auto ms = static_cast<std::uint32_t>(
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() %
      60000);
  --n;  // over the CR
  for (int i = 3; i >= 0; --i) out[n++] = detail::hex_digit(ms >> (4 * i));
  out[n++] = '\r';
  return n;
}

SlcanAdapterBus::SlcanAdapterBus(int fd, std::string name, SlcanAdapterIdentity identity)
    : fd_(fd), name_(std::move(name)), state_(identity) {
  const int flags = ::fcntl(fd_, F_GETFL);
  if (flags >= 0) ::fcntl(fd_, F_SETFL, flags | O_NONBLOCK);
}

SlcanAdapterBus::~SlcanAdapterBus() {
  if (fd_ >= 0) ::close(fd_);
}

void SlcanAdapterBus::flush_out() noexcept {
  while (out_length_ > 0) {
    const ssize_t w = ::write(fd_, out_, out_length_);
    if (w <= 0) return;  // EAGAIN: the host is not reading; keep the rest
    const auto written = static_cast<std::size_t>(w);
    std::memmove(out_, out_ + written, out_length_ - written);
    out_length_ -= written;
  }
}

void SlcanAdapterBus::write_out(const char* data, std::size_t n) noexcept {
  flush_out();
  if (out_length_ + n > sizeof out_) {
    ++counts_.dropped_overflow;
    return;
  }
  std::memcpy(out_ + out_length_, data, n);
  out_length_ += n;
  flush_out();
}

SendStatus SlcanAdapterBus::try_send(const CanFrame& frame) noexcept {
  if (!is_valid(frame)) return SendStatus::invalid;
  char buf[40];
  const std::size_t n = state_.encode_for_host(frame, MonoClock::now(), buf);
  if (n == 0) {
    ++counts_.dropped_closed;  // the host has not opened the channel: it hears nothing
    return SendStatus::ok;
  }
  write_out(buf, n);
  return SendStatus::ok;
}

void SlcanAdapterBus::poll(Duration timeout, RxBatch& out) noexcept {
  out.clear();
  flush_out();
  detail::wait_readable(fd_, timeout);
  // Small reads, so that one buffer's lines (at least 2 bytes each: 16 events, 6 frames of
  // 5 bytes) always fit the batch; the rest waits in the tty for the next poll.
  char buf[32];
  for (;;) {
    if (out.frame_count + sizeof buf / 5 > RxBatch::kMaxFrames ||
        out.event_count + sizeof buf / 2 > RxBatch::kMaxEvents) {
      out.more = true;
      return;
    }
    const ssize_t r = ::read(fd_, buf, sizeof buf);
    if (r <= 0) return;  // EAGAIN, or nobody on the other end yet (a pty without its host)
    const MonoTime now = MonoClock::now();
    splitter_.feed(buf, static_cast<std::size_t>(r), [&](std::string_view line, bool too_long) {
      ++counts_.commands;
      SlcanCommandResult res;
      if (too_long) {
        res = bad(SlcanReason::too_long);
      } else if (line.size() == 1 && line[0] == '\a') {
        return;  // a BELL from the host side is no command
      } else {
        res = state_.handle(line);
      }
      if (res.reply_length > 0) write_out(res.reply, res.reply_length);
      if (res.malformed) {
        ++counts_.refused;
        out.push_event(BusEventKind::malformed_input,
                       malformed::slcan_base + static_cast<std::uint32_t>(res.reason), now);
      } else if (res.reply_length == 1 && res.reply[0] == '\a') {
        ++counts_.refused;
        out.push_event(BusEventKind::adapter_error, static_cast<std::uint8_t>(line[0]), now);
      }
      if (res.transmit) {
        CanFrame f = res.frame;
        f.time = now;
        out.push_frame(f);
        ++counts_.transmitted;
      }
      if (line.size() == 1 && (line[0] == 'O' || line[0] == 'L') && !res.malformed &&
          res.reply[0] == '\r') {
        ++counts_.opens;
      }
    });
  }
}

std::unique_ptr<SlcanAdapterBus> open_slcan_adapter(const SlcanOptions& options) {
  return std::make_unique<SlcanAdapterBus>(open_raw_tty(options), options.name);
}

}  // namespace nav::can
