#pragma once
// SLCAN (Lawicel ASCII) over a serial line: USB CAN adapters (CANable, USBtin, Lawicel CANUSB)
// without a kernel driver. The codec is pure functions (tested without a tty); SlcanBus runs it
// over a raw-mode tty.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "nav/can/bus.hpp"

namespace nav::can {

/// What one SLCAN line (without its terminator) is.
enum class SlcanKind : int {
  frame = 0,      ///< t/T/r/R: a received frame
  ack = 1,        ///< empty line (a CR reply), or z/Z after a transmit
  error = 2,      ///< BELL: the adapter rejected the last command
  status = 3,     ///< Fxx: status flags (see SlcanStatus)
  other = 4,      ///< a known reply we ignore (V/N version, serial number)
  malformed = 5,  ///< see SlcanMessage::reason
};

/// Bits of the `F` status reply.
struct SlcanStatus {
  static constexpr std::uint8_t rx_fifo_full = 0x01;
  static constexpr std::uint8_t tx_fifo_full = 0x02;
  static constexpr std::uint8_t error_warning = 0x04;
  static constexpr std::uint8_t data_overrun = 0x08;
  static constexpr std::uint8_t error_passive = 0x20;
  static constexpr std::uint8_t arbitration_lost = 0x40;
  static constexpr std::uint8_t bus_error = 0x80;
};

/// Why a line was not understood; `malformed::slcan_base + reason` is the `malformed_input`
/// detail.
enum class SlcanReason : std::uint8_t {
  too_long = 0,
  short_frame = 1,
  id_not_hex = 2,
  id_range = 3,
  bad_length = 4,
  short_data = 5,
  data_not_hex = 6,
  timestamp_not_hex = 7,
  trailing = 8,
  bad_status = 9,
  unknown_reply = 10,
  unknown_command = 11,  ///< adapter side: a host command it does not know
  bad_argument = 12,     ///< adapter side: S/s/Z with a malformed argument
};
const char* slcan_reason_text(SlcanReason reason);

struct SlcanMessage {
  SlcanKind kind = SlcanKind::malformed;
  CanFrame frame{};            ///< kind == frame
  std::uint8_t status = 0;     ///< kind == status
  bool has_timestamp = false;  ///< the adapter appended a 16-bit millisecond stamp
  std::uint16_t timestamp_ms = 0;
  const char* reason = "";  ///< kind == malformed: a static string
  SlcanReason reason_code = SlcanReason::unknown_reply;
};

/// Decodes one line. Tolerant of dialects: lowercase hex, an optional 4-digit timestamp,
/// z/Z transmit acknowledgements, a leading BELL.
SlcanMessage decode_slcan_line(std::string_view line);

/// Encodes a frame as `tIIILDD..\r` / `TIIIIIIIILDD..\r` / `r…` / `R…` into `out` (at least
/// 32 bytes). Returns the length, or 0 for an invalid frame.
std::size_t encode_slcan_frame(const CanFrame& frame, char* out);

/// `S0`..`S8` for the standard bit rates (10k … 1M); -1 for any other rate.
int slcan_bitrate_code(std::uint32_t bitrate);

/// Splits a byte stream into lines at CR or LF; BELL (0x07) is a line of its own. Fixed line
/// buffer; an over-long line is passed on with `too_long` set (its text truncated).
class SlcanLineSplitter {
 public:
  static constexpr std::size_t kMaxLine = 64;
  /// Feeds bytes; `on_line(std::string_view line, bool too_long)` is called per complete line.
  template <typename OnLine>
  void feed(const char* data, std::size_t n, OnLine&& on_line) {
    for (std::size_t i = 0; i < n; ++i) {
      const char c = data[i];
      if (c == '\a') {
        flush_partial(on_line);
        on_line(std::string_view("\a", 1), false);
      } else if (c == '\r' || c == '\n') {
        // CR LF from some adapters: the LF after a CR is not a second (empty) reply.
        if (!(c == '\n' && last_was_cr_ && length_ == 0)) {
          on_line(std::string_view(line_, length_), overflow_);
        }
        length_ = 0;
        overflow_ = false;
      } else if (length_ < kMaxLine) {
        line_[length_++] = c;
      } else {
        overflow_ = true;
      }
      last_was_cr_ = c == '\r';
    }
  }

 private:
  template <typename OnLine>
  void flush_partial(OnLine& on_line) {
    if (length_ > 0) on_line(std::string_view(line_, length_), overflow_);
    overflow_ = false;
    length_ = 0;
  }
  char line_[kMaxLine]{};
  std::size_t length_ = 0;
  bool overflow_ = false;
  bool last_was_cr_ = false;
};

struct SlcanOptions {
  std::string tty;                  ///< /dev/ttyACM0
  std::uint32_t tty_baud = 115200;  ///< ignored by USB CDC adapters, needed by UART ones
  std::uint32_t bitrate = 250000;   ///< CAN bit rate (S code); ODrive's default
  bool configure_adapter = true;    ///< send C, Sn, O at start (false for a test peer)
  std::string name = "slcan0";
};

/// Opens the tty (raw mode, non-blocking) and sends `C`, `Sn`, `O`. Throws nav::Error when the
/// tty cannot be opened or configured.
std::unique_ptr<Bus> open_slcan(const SlcanOptions& options);

/// Opens the tty in raw mode, non-blocking, at `tty_baud`; returns the descriptor. Throws
/// nav::Error like open_slcan. (Shared with the adapter end, slcan_adapter.hpp.)
int open_raw_tty(const SlcanOptions& options);

/// Runs SLCAN over an already-open descriptor (takes ownership); for ptys and tests.
std::unique_ptr<Bus> make_slcan_on_fd(int fd, const SlcanOptions& options);

}  // namespace nav::can
