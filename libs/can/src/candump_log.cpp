#include "nav/can/candump_log.hpp"

#include <cerrno>
#include <cstring>
#include <ctime>
#include <fstream>
#include <thread>

#include "hex.hpp"
#include "nav/core/error.hpp"

namespace nav::can {
namespace {

std::int64_t wall_now_us() {
  timespec ts{};
  ::clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

bool is_space(char c) { return c == ' ' || c == '\t'; }

}  // namespace

bool parse_candump_line(std::string_view line, LogRecord& out, const char** reason) {
  const auto fail = [&](const char* why) {
    if (reason != nullptr) *reason = why;
    return false;
  };
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.remove_suffix(1);
  std::size_t i = 0;
  if (i >= line.size() || line[i] != '(') return fail("expected '(' and a timestamp");
  ++i;
  std::int64_t sec = 0;
  std::size_t digits = 0;
  while (i < line.size() && line[i] >= '0' && line[i] <= '9') {
    sec = sec * 10 + (line[i] - '0');
    ++i;
    if (++digits > 12) return fail("timestamp seconds too long");
  }
  if (digits == 0 || i >= line.size() || line[i] != '.') {
    return fail("timestamp must be SECONDS.MICROSECONDS");
  }
  ++i;
  std::int64_t us = 0;
  digits = 0;
  while (i < line.size() && line[i] >= '0' && line[i] <= '9') {
    us = us * 10 + (line[i] - '0');
    ++i;
    // Stop at the seventh: an endless fraction would overflow `us`.
    if (++digits > 6) return fail("timestamp must have six fractional digits");
  }
  if (digits != 6) return fail("timestamp must have six fractional digits");
  if (i >= line.size() || line[i] != ')') return fail("expected ')' after the timestamp");
  ++i;
  if (i >= line.size() || !is_space(line[i])) return fail("expected a space after ')'");
  while (i < line.size() && is_space(line[i])) ++i;
  const std::size_t iface_begin = i;
  while (i < line.size() && !is_space(line[i])) ++i;
  if (i == iface_begin) return fail("missing interface name");
  std::string_view iface = line.substr(iface_begin, i - iface_begin);
  // Interface names are printable (Linux: up to 15 characters): a NUL or control byte is a
  // corrupt line, and would not survive being written back.
  for (const char c : iface) {
    if (c < '!' || c > '~') return fail("interface name must be printable ASCII");
  }
  while (i < line.size() && is_space(line[i])) ++i;
  const std::size_t frame_begin = i;
  while (i < line.size() && !is_space(line[i])) ++i;
  std::string_view text = line.substr(frame_begin, i - frame_begin);
  // candump of newer can-utils may append a direction flag (T/R); tolerate one trailing word.
  while (i < line.size() && is_space(line[i])) ++i;
  if (i < line.size()) {
    const std::string_view rest = line.substr(i);
    if (rest != "T" && rest != "R") return fail("unexpected text after the frame");
  }
  if (text.find("##") != std::string_view::npos) return fail("CAN FD frames are not supported");
  CanFrame f;
  bool error_frame = false;
  // An error frame: CAN_ERR_FLAG (0x20000000) in an 8-digit id; the rest of the id is the
  // error class. Parsed as an extended frame with the flag digit cleared.
  char copy[64];
  if (text.size() > 8 && text[8] == '#' && text.size() < sizeof copy) {
    const int top = detail::hex_value(text[0]);
    if (top >= 0 && (top & 0x2) != 0 && (top & 0xC) == 0) {
      std::memcpy(copy, text.data(), text.size());
      copy[0] = detail::hex_digit(static_cast<unsigned>(top & ~0x2));
      if (!parse_compact(copy, text.size(), f) || f.rtr) {
        return fail("error frame must be 2000CCCC#DATA (error class, up to 8 data bytes)");
      }
      error_frame = true;  // f.extended stays set: the class is as wide as an extended id
    }
  }
  if (!error_frame && !parse_compact(text.data(), text.size(), f)) {
    return fail(
        "frame must be III#DATA, IIIIIIII#DATA (hex, up to 8 bytes), …#R or an error frame "
        "2000CCCC#DATA");
  }
  out.wall_us = sec * 1000000 + us;
  out.interface.assign(iface);
  out.frame = f;
  out.error_frame = error_frame;
  return true;
}

std::vector<LogRecord> read_candump_log(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open log: " + std::strerror(errno));
  std::vector<LogRecord> records;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    LogRecord r;
    const char* reason = "";
    if (!parse_candump_line(line, r, &reason)) {
      throw Error(SourceLocation{path, number, 1}, std::string("not a candump -L line: ") + reason);
    }
    records.push_back(std::move(r));
  }
  return records;
}

LogWriter::LogWriter(const std::string& path) {
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) throw Error(path + ": cannot create log: " + std::strerror(errno));
  mono_origin_ = MonoClock::now();
  wall_origin_us_ = wall_now_us();
}

LogWriter::~LogWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

std::size_t LogWriter::format_line(std::int64_t wall_us, const std::string& interface,
                                   const CanFrame& frame, char* out, bool error_frame) {
  char compact[40];
  if (error_frame) {
    // candump -e -L: the error class with CAN_ERR_FLAG, 8 digits, then the data bytes.
    CanFrame e = frame;
    e.id = frame.id & kExtendedIdMask;
    e.extended = true;
    e.rtr = false;
    format_compact(e, compact);
    compact[0] = detail::hex_digit(static_cast<unsigned>(detail::hex_value(compact[0]) | 0x2));
  } else {
    format_compact(frame, compact);
  }
  const int n = std::snprintf(
      out, 96, "(%010lld.%06lld) %.16s %s\n", static_cast<long long>(wall_us / 1000000),
      static_cast<long long>(wall_us % 1000000), interface.c_str(), compact);
  return n > 0 ? static_cast<std::size_t>(n) : 0;
}

void LogWriter::write(const CanFrame& frame, const std::string& interface) noexcept {
  const MonoTime t = frame.time == MonoTime{} ? MonoClock::now() : frame.time;
  const std::int64_t wall_us =
      wall_origin_us_ +
      std::chrono::duration_cast<std::chrono::microseconds>(t - mono_origin_).count();
  char line[96];
  const std::size_t n = format_line(wall_us, interface, frame, line);
  std::fwrite(line, 1, n, file_);
}

void LogWriter::write_error_frame(std::uint32_t error_class, MonoTime time,
                                  const std::string& interface) noexcept {
  CanFrame f;
  f.id = error_class & kExtendedIdMask;
  f.dlc = 8;  // CAN_ERR_DLC
  const MonoTime t = time == MonoTime{} ? MonoClock::now() : time;
  const std::int64_t wall_us =
      wall_origin_us_ +
      std::chrono::duration_cast<std::chrono::microseconds>(t - mono_origin_).count();
  char line[96];
  const std::size_t n = format_line(wall_us, interface, f, line, true);
  std::fwrite(line, 1, n, file_);
}

void LogWriter::flush() noexcept { std::fflush(file_); }

RecordingBus::RecordingBus(std::unique_ptr<Bus> inner, const std::string& log_path)
    : inner_(std::move(inner)), writer_(log_path) {}

SendStatus RecordingBus::try_send(const CanFrame& frame) noexcept {
  const SendStatus s = inner_->try_send(frame);
  if (s == SendStatus::ok) {
    CanFrame f = frame;
    if (f.time == MonoTime{}) f.time = MonoClock::now();
    writer_.write(f, inner_->name());
  }
  return s;
}

void RecordingBus::poll(Duration timeout, RxBatch& out) noexcept {
  inner_->poll(timeout, out);
  // Error frames first: a batch's events were seen no later than its frames were handed out.
  for (std::size_t i = 0; i < out.event_count; ++i) {
    if (out.events[i].kind == BusEventKind::error_frame) {
      writer_.write_error_frame(out.events[i].detail, out.events[i].time, inner_->name());
    }
  }
  for (std::size_t i = 0; i < out.frame_count; ++i) writer_.write(out.frames[i], inner_->name());
}

void LogReplayBus::deliver(std::size_t k, MonoTime time, RxBatch& out) const noexcept {
  const LogRecord& r = records_[k];
  if (r.error_frame) {
    out.push_event(BusEventKind::error_frame, r.frame.id, time);
    return;
  }
  CanFrame f = r.frame;
  f.time = time;
  out.push_frame(f);
}

LogReplayBus::LogReplayBus(const LogReplayOptions& options)
    : records_(read_candump_log(options.path)), paced_(options.paced) {
  name_ = records_.empty() ? std::string("log0") : records_.front().interface;
  if (!options.sent_log_path.empty())
    sent_log_ = std::make_unique<LogWriter>(options.sent_log_path);
}

SendStatus LogReplayBus::try_send(const CanFrame& frame) noexcept {
  if (!is_valid(frame)) return SendStatus::invalid;
  if (sent_log_) sent_log_->write(frame, name_);
  if (is_host_ != nullptr && in_cycle_) {
    // The replay sends in the recorded order: each send is compared with the next recorded
    // send and consumes it, equal or not, so one differing value does not shift the rest.
    ++match_.frames_sent;
    ++cycle_sends_;
    if (host_next_ >= records_.size() || !(records_[host_next_].frame == frame)) {
      ++match_.frames_unmatched;
      ++cycle_unmatched_;
    }
    if (host_next_ < records_.size()) host_next_ = next_host(host_next_ + 1);
  }
  return SendStatus::ok;
}

MonoTime LogReplayBus::due(std::size_t k) const {
  return start_ + std::chrono::microseconds(records_[k].wall_us - records_.front().wall_us);
}

void LogReplayBus::poll(Duration timeout, RxBatch& out) noexcept {
  out.clear();
  if (is_host_ != nullptr) {
    // The frames received before this cycle's first recorded send (the consumed sends of
    // earlier cycles in between are skipped).
    if (!in_cycle_) begin_cycle();
    while (next_ < rx_limit_ && !out.full()) {
      if (out.event_count + 1 >= RxBatch::kMaxEvents) {
        out.more = true;  // a run of error frames: the rest at the next poll
        break;
      }
      if (!is_host(next_)) deliver(next_, due(next_), out);
      ++next_;
    }
    if (rx_limit_ == records_.size() && next_ == rx_limit_ && !end_reported_) {
      end_reported_ = true;
      out.push_event(BusEventKind::end_of_log, static_cast<std::uint32_t>(records_.size()),
                     cycle_time_);
    }
    return;
  }
  const MonoTime now = MonoClock::now();
  if (!started_) {
    started_ = true;
    start_ = now;
  }
  if (paced_ && next_ < records_.size() && due(next_) > now && timeout > Duration::zero()) {
    // Nothing due yet: wait for the next frame or the timeout, whichever comes first.
    const MonoTime until = std::min(due(next_), now + timeout);
    std::this_thread::sleep_until(until);
  }
  const MonoTime t = MonoClock::now();
  while (next_ < records_.size() && !out.full() && (!paced_ || due(next_) <= t)) {
    if (out.event_count + 1 >= RxBatch::kMaxEvents) {
      out.more = true;
      break;
    }
    deliver(next_, paced_ ? due(next_) : t, out);
    ++next_;
  }
  if (next_ == records_.size() && !end_reported_) {
    end_reported_ = true;
    out.push_event(BusEventKind::end_of_log, static_cast<std::uint32_t>(records_.size()), t);
  }
}

void LogReplayBus::step_by_cycles(HostFrameTest host_test, const void* context) {
  is_host_ = host_test;
  host_context_ = context;
  start_ = MonoClock::now();
  started_ = true;
  past_end_time_ = start_;
  host_next_ = next_host(0);
}

std::size_t LogReplayBus::next_host(std::size_t from) const noexcept {
  while (from < records_.size() && !is_host(from)) ++from;
  return from;
}

std::size_t LogReplayBus::recorded_sends_left() const noexcept {
  std::size_t n = 0;
  for (std::size_t k = host_next_; k < records_.size(); k = next_host(k + 1)) ++n;
  return n;
}

MonoTime LogReplayBus::begin_cycle() noexcept {
  if (is_host_ == nullptr) return MonoClock::now();
  if (in_cycle_) return cycle_time_;
  in_cycle_ = true;
  cycle_sends_ = cycle_unmatched_ = 0;
  // The recorded cycle began with its first send; it had received everything logged before.
  rx_limit_ = host_next_;
  if (host_next_ < records_.size()) {
    cycle_time_ = due(host_next_);
  } else {
    cycle_time_ = past_end_time_;
    if (!records_.empty()) cycle_time_ = std::max(cycle_time_, due(records_.size() - 1));
  }
  return cycle_time_;
}

void LogReplayBus::end_cycle(double cycle_s) noexcept {
  if (is_host_ == nullptr) return;
  if (!in_cycle_) begin_cycle();
  if (rx_limit_ < records_.size()) {
    ++match_.cycles;
    if (cycle_sends_ > 0 && cycle_unmatched_ == 0) ++match_.cycles_matched;
  }
  past_end_time_ = cycle_time_ + from_seconds(cycle_s);
  in_cycle_ = false;
}

}  // namespace nav::can
