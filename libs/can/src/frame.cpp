#include "nav/can/frame.hpp"

#include "hex.hpp"
#include "nav/can/bus.hpp"

namespace nav::can {

bool is_valid(const CanFrame& frame) {
  const std::uint32_t mask = frame.extended ? kExtendedIdMask : kStandardIdMask;
  return (frame.id & ~mask) == 0 && frame.dlc <= kMaxDlc;
}

CanFrame make_frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes, bool extended) {
  CanFrame f;
  f.id = id;
  f.extended = extended;
  for (std::uint8_t b : bytes) {
    if (f.dlc == kMaxDlc) break;
    f.data[f.dlc++] = b;
  }
  return f;
}

std::size_t format_compact(const CanFrame& frame, char* out) {
  std::size_t n = 0;
  const int id_digits = frame.extended ? 8 : 3;
  for (int i = id_digits - 1; i >= 0; --i)
    out[n++] = detail::hex_digit((frame.id >> (4 * i)) & 0xF);
  out[n++] = '#';
  if (frame.rtr) {
    out[n++] = 'R';
    // can-utils prints a non-zero requested length after the R.
    if (frame.dlc > 0 && frame.dlc <= kMaxDlc) out[n++] = detail::hex_digit(frame.dlc);
  } else {
    for (std::size_t i = 0; i < frame.dlc && i < kMaxDlc; ++i) {
      out[n++] = detail::hex_digit(frame.data[i] >> 4);
      out[n++] = detail::hex_digit(frame.data[i] & 0xF);
    }
  }
  out[n] = '\0';
  return n;
}

std::string to_string(const CanFrame& frame) {
  char buf[40];
  const std::size_t n = format_compact(frame, buf);
  return std::string(buf, n);
}

bool parse_compact(const char* text, std::size_t length, CanFrame& out) {
  std::size_t hash = 0;
  while (hash < length && text[hash] != '#') ++hash;
  if (hash == length || (hash != 3 && hash != 8)) return false;
  CanFrame f;
  f.extended = hash == 8;
  std::uint32_t id = 0;
  for (std::size_t i = 0; i < hash; ++i) {
    const int v = detail::hex_value(text[i]);
    if (v < 0) return false;
    id = (id << 4) | static_cast<std::uint32_t>(v);
  }
  if ((id & ~(f.extended ? kExtendedIdMask : kStandardIdMask)) != 0) return false;
  f.id = id;
  std::size_t i = hash + 1;
  if (i < length && (text[i] == 'R' || text[i] == 'r')) {
    f.rtr = true;
    ++i;
    if (i < length) {
      const int v = detail::hex_value(text[i]);
      if (v < 0 || v > static_cast<int>(kMaxDlc) || i + 1 != length) return false;
      f.dlc = static_cast<std::uint8_t>(v);
      ++i;
    }
    out = f;
    return i == length;
  }
  while (i < length) {
    if (text[i] == '.') {
      ++i;
      continue;
    }
    if (i + 1 >= length || f.dlc == kMaxDlc) return false;
    const int hi = detail::hex_value(text[i]);
    const int lo = detail::hex_value(text[i + 1]);
    if (hi < 0 || lo < 0) return false;
    f.data[f.dlc++] = static_cast<std::uint8_t>((hi << 4) | lo);
    i += 2;
  }
  out = f;
  return true;
}

const char* to_string(BusEventKind kind) {
  switch (kind) {
    case BusEventKind::error_frame:
      return "error_frame";
    case BusEventKind::error_warning:
      return "error_warning";
    case BusEventKind::error_passive:
      return "error_passive";
    case BusEventKind::bus_off:
      return "bus_off";
    case BusEventKind::restarted:
      return "restarted";
    case BusEventKind::adapter_status:
      return "adapter_status";
    case BusEventKind::rx_overflow:
      return "rx_overflow";
    case BusEventKind::malformed_input:
      return "malformed_input";
    case BusEventKind::adapter_error:
      return "adapter_error";
    case BusEventKind::end_of_log:
      return "end_of_log";
    case BusEventKind::device_lost:
      return "device_lost";
    case BusEventKind::sequence_gap:
      return "sequence_gap";
  }
  return "?";
}

}  // namespace nav::can
