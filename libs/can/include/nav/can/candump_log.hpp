#pragma once
// can-utils `candump -L` log lines, `(1436509052.249713) can0 02D#0000204000000000`: six
// fractional digits of wall-clock seconds, interface, compact frame (R for remote requests).
// LogWriter records (used by RecordingBus), read_candump_log loads, LogReplayBus replays.

#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "nav/can/bus.hpp"

namespace nav::can {

struct LogRecord {
  std::int64_t wall_us = 0;  ///< microseconds since the Unix epoch
  std::string interface;
  CanFrame frame{};
  /// An error frame (`candump -e -L`, python-can's writer: `CAN_ERR_FLAG` 0x20000000 in an
  /// 8-digit id, e.g. `20000080#0000000000000000`): `frame.id` holds the error class bits
  /// (`can_id` without the flag; `frame.extended` set, the class is 29 bits wide),
  /// `frame.data` the controller details. Not a frame on the bus:
  /// a replay delivers it as an `error_frame` event.
  bool error_frame = false;
};

/// Linux `CAN_ERR_FLAG`, as candump writes it in the id of an error frame.
constexpr std::uint32_t kCanErrFlag = 0x20000000U;

/// Parses one line (trailing newline allowed); returns false and sets `reason` (a static
/// string) when it is not a candump -L line of a classic frame.
bool parse_candump_line(std::string_view line, LogRecord& out, const char** reason);

/// Loads a whole log; throws nav::Error "FILE:LINE:COL: error: …" at the first bad line.
std::vector<LogRecord> read_candump_log(const std::string& path);

/// Appends candump -L lines to a file. Frame monotonic times are mapped to wall-clock time by
/// the offset between the clocks when the writer was opened, so stamps in one log are
/// mutually consistent. write() formats into a fixed buffer (no allocation).
class LogWriter {
 public:
  /// Throws nav::Error when the file cannot be created.
  explicit LogWriter(const std::string& path);
  ~LogWriter();
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;

  void write(const CanFrame& frame, const std::string& interface) noexcept;
  /// An error frame as candump -e -L writes it: `2000CCCC#` + 8 data bytes (zero: a bus event
  /// carries only the error class).
  void write_error_frame(std::uint32_t error_class, MonoTime time,
                         const std::string& interface) noexcept;
  void flush() noexcept;

  /// The `(SECONDS.MICROS) IFACE FRAME\n` line for a wall-clock stamp, into `out` (>= 96 bytes).
  /// With `error_frame`, `frame.id` is the error class and the id is written with
  /// `CAN_ERR_FLAG` in 8 digits.
  static std::size_t format_line(std::int64_t wall_us, const std::string& interface,
                                 const CanFrame& frame, char* out, bool error_frame = false);

 private:
  std::FILE* file_ = nullptr;
  MonoTime mono_origin_{};
  std::int64_t wall_origin_us_ = 0;
};

/// Wraps a bus and logs every frame sent successfully, every frame received and every
/// `error_frame` event (as an error frame line).
class RecordingBus final : public Bus {
 public:
  RecordingBus(std::unique_ptr<Bus> inner, const std::string& log_path);
  SendStatus try_send(const CanFrame& frame) noexcept override;
  void poll(Duration timeout, RxBatch& out) noexcept override;
  int fd() const noexcept override { return inner_->fd(); }
  const std::string& name() const noexcept override { return inner_->name(); }
  void flush() noexcept { writer_.flush(); }

 private:
  std::unique_ptr<Bus> inner_;
  LogWriter writer_;
};

struct LogReplayOptions {
  std::string path;
  bool paced = true;          ///< deliver frames at their recorded spacing; false: at once
  std::string sent_log_path;  ///< if set, frames sent to the replay bus are logged there
};

/// Which recorded frames the host sent itself (WheelDrives::is_host_frame).
using HostFrameTest = bool (*)(const void* context, const CanFrame& frame);

/// How the replayed commands compare with the recorded ones (stepped replay).
struct ReplayMatch {
  std::size_t cycles = 0;          ///< cycles replayed while recorded sends were left
  std::size_t cycles_matched = 0;  ///< of those, cycles whose every send equals the recorded one
  std::size_t frames_sent = 0;
  std::size_t frames_unmatched = 0;  ///< sends that differ from the recorded send they replay
};

/// `log:FILE`: plays a recorded log back as received traffic and accepts sends (optionally
/// logging them, so a replay's commands can be compared with the recording's). No
/// descriptor: fd() is -1.
///
/// Two ways to play: by the wall clock (paced or at once: every frame in the log, the
/// protocols ignore the command ids they send themselves), or *stepped* on the log's own clock
/// (see step_by_cycles): the run loop's cycles follow the recorded ones exactly, each seeing
/// the frames the recorded cycle saw, so a deterministic controller reproduces its commands
/// bit for bit whatever the machine's load.
class LogReplayBus final : public Bus {
 public:
  explicit LogReplayBus(const LogReplayOptions& options);
  SendStatus try_send(const CanFrame& frame) noexcept override;
  void poll(Duration timeout, RxBatch& out) noexcept override;
  int fd() const noexcept override { return -1; }
  const std::string& name() const noexcept override { return name_; }
  bool finished() const { return next_ == records_.size(); }
  void flush() noexcept {
    if (sent_log_) sent_log_->flush();
  }

  /// Switches to stepped replay. `host_test` tells the frames the recorded host sent itself.
  /// The replayed host sends the same frames in the same order, so each replayed send is
  /// matched with the next recorded one: that keeps the replay aligned with the recording
  /// through cycles that received nothing, late cycles and repeated ids. begin_cycle() gives the
  /// cycle's time: that of the next recorded send (on the monotonic clock of this replay);
  /// poll() then delivers the frames received before it, with their recorded stamps, and never
  /// waits; end_cycle() closes the cycle. Past the last recorded send time goes on by a period a
  /// cycle with nothing received (the drives fall silent, as when a recording stops).
  void step_by_cycles(HostFrameTest host_test, const void* context);
  MonoTime begin_cycle() noexcept;
  void end_cycle(double cycle_s) noexcept;
  const ReplayMatch& match() const { return match_; }
  /// Recorded sends the replay has not sent (yet).
  std::size_t recorded_sends_left() const noexcept;

 private:
  MonoTime due(std::size_t k) const;
  bool is_host(std::size_t k) const noexcept {
    return !records_[k].error_frame && is_host_(host_context_, records_[k].frame);
  }
  /// Delivers record k (a frame, or an error frame as an event) stamped `time`.
  void deliver(std::size_t k, MonoTime time, RxBatch& out) const noexcept;
  std::size_t next_host(std::size_t from) const noexcept;

  std::vector<LogRecord> records_;
  std::size_t next_ = 0;
  bool paced_ = true;
  bool started_ = false;
  bool end_reported_ = false;
  MonoTime start_{};
  std::string name_;
  std::unique_ptr<LogWriter> sent_log_;

  // Stepped replay.
  HostFrameTest is_host_ = nullptr;
  const void* host_context_ = nullptr;
  bool in_cycle_ = false;
  std::size_t host_next_ = 0;  ///< the next recorded send not yet replayed
  std::size_t rx_limit_ = 0;   ///< this cycle receives the frames logged before this
  MonoTime cycle_time_{};
  MonoTime past_end_time_{};
  std::size_t cycle_sends_ = 0;
  std::size_t cycle_unmatched_ = 0;
  ReplayMatch match_{};
};

}  // namespace nav::can
