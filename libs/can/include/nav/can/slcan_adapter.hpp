#pragma once
// The adapter end of SLCAN: what a USB-CAN adapter does with the host's ASCII lines. nav-sim
// plays the adapter on a pseudo-terminal (or a tty), so nav-run, python-can's `slcan`
// interface and can-utils' `slcand` see a real one.
//
// Dialect: the Lawicel CANUSB command set (the one python-can and slcand speak), answered as
// the Lawicel manual says — CR for a command done, BELL (0x07) for one refused, `z`/`Z` CR
// after a transmitted standard/extended frame, `Vhhss` CR, `Nxxxx` CR, `Fxx` CR — with one
// leniency of CANable/USBtin firmware: `C` on a closed channel is answered CR, not BELL, so a
// host's defensive close at start-up is not an error. See docs/can.md for the table.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "nav/can/bus.hpp"
#include "nav/can/slcan.hpp"

namespace nav::can {

struct SlcanAdapterIdentity {
  const char* version = "1013";  ///< `V` reply digits: hardware 10, software 13
  const char* serial = "NS01";   ///< `N` reply: four characters
};

/// What the adapter does with one host command line (without its CR): the reply to write and,
/// for a transmit command, the frame to put on the bus. Pure: tested without a tty.
struct SlcanCommandResult {
  bool transmit = false;  ///< `frame` goes on the bus
  CanFrame frame{};
  bool malformed = false;  ///< the line was not a command (reason says why); reply is BELL
  SlcanReason reason = SlcanReason::unknown_command;
  char reply[16]{};
  std::size_t reply_length = 0;
};

class SlcanAdapterState {
 public:
  explicit SlcanAdapterState(SlcanAdapterIdentity identity = {}) : identity_(identity) {}

  /// Applies one command line.
  SlcanCommandResult handle(std::string_view line) noexcept;

  /// Encodes a frame seen on the bus for the host (`t…`/`T…`/`r…`/`R…`, the 4-digit
  /// millisecond stamp after `Z1`) into `out` (>= 40 bytes); 0 while the channel is closed.
  std::size_t encode_for_host(const CanFrame& frame, MonoTime now, char* out) const noexcept;

  bool is_open() const noexcept { return open_; }
  bool listen_only() const noexcept { return listen_only_; }
  /// The `S` code last set (0..8 = 10k…1M), -1 for a custom `s` BTR value.
  int bitrate_code() const noexcept { return bitrate_code_; }
  bool timestamps() const noexcept { return timestamps_; }

 private:
  SlcanAdapterIdentity identity_;
  bool open_ = false;
  bool listen_only_ = false;
  bool timestamps_ = false;
  int bitrate_code_ = 5;  // 250k until told otherwise
};

/// Counters of an adapter bus, for nav-sim's report.
struct SlcanAdapterCounts {
  std::uint64_t commands = 0;          ///< host lines handled
  std::uint64_t refused = 0;           ///< answered BELL (malformed, or not allowed now)
  std::uint64_t transmitted = 0;       ///< host frames put on the bus
  std::uint64_t dropped_closed = 0;    ///< bus frames not forwarded: the channel was closed
  std::uint64_t dropped_overflow = 0;  ///< bus frames not forwarded: the host did not read
  std::uint32_t opens = 0;             ///< times the host opened the channel
};

/// The adapter end as a Bus (the drives' view): try_send is a frame on the CAN bus, forwarded
/// to the host while the channel is open (always `ok`: the frame was on the bus even when the
/// host does not listen); poll() reads the host's commands, answers them at once and returns
/// the frames it transmitted. A malformed host line is answered BELL and reported as
/// `malformed_input`.
class SlcanAdapterBus final : public Bus {
 public:
  /// Takes ownership of `fd` (made non-blocking).
  SlcanAdapterBus(int fd, std::string name, SlcanAdapterIdentity identity = {});
  ~SlcanAdapterBus() override;
  SendStatus try_send(const CanFrame& frame) noexcept override;
  void poll(Duration timeout, RxBatch& out) noexcept override;
  int fd() const noexcept override { return fd_; }
  const std::string& name() const noexcept override { return name_; }

  const SlcanAdapterState& state() const noexcept { return state_; }
  const SlcanAdapterCounts& counts() const noexcept { return counts_; }

 private:
  void write_out(const char* data, std::size_t n) noexcept;
  void flush_out() noexcept;

  int fd_ = -1;
  std::string name_;
  SlcanAdapterState state_;
  SlcanLineSplitter splitter_;
  SlcanAdapterCounts counts_{};
  char out_[8192]{};
  std::size_t out_length_ = 0;
};

/// The adapter end on an existing tty (raw mode; a null-modem cable, one end of a socat pair).
std::unique_ptr<SlcanAdapterBus> open_slcan_adapter(const SlcanOptions& options);

}  // namespace nav::can
