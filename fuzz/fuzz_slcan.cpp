// SLCAN: the byte stream from a serial adapter, split into lines and decoded; and the same
// lines as host commands to the adapter end (nav-sim's): a reply of CR, BELL or a short line,
// frames only while open, and valid.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "nav/can/slcan.hpp"
#include "nav/can/slcan_adapter.hpp"

using nav::can::SlcanKind;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  nav::can::SlcanLineSplitter splitter;
  nav::can::SlcanAdapterState adapter;
  splitter.feed(reinterpret_cast<const char*>(data), size, [&](std::string_view line, bool) {
    const bool was_open = adapter.is_open();
    const nav::can::SlcanCommandResult r = adapter.handle(line);
    if (r.reply_length > sizeof r.reply) std::abort();
    if (r.malformed && !(r.reply_length == 1 && r.reply[0] == '\a')) std::abort();
    if (r.transmit && (!was_open || !nav::can::is_valid(r.frame))) std::abort();
    if (line.size() > nav::can::SlcanLineSplitter::kMaxLine) std::abort();
    const nav::can::SlcanMessage m = nav::can::decode_slcan_line(line);
    if (m.kind == SlcanKind::malformed && m.reason == nullptr) std::abort();
    if (m.kind != SlcanKind::frame) return;
    if (!nav::can::is_valid(m.frame)) std::abort();
    // A decoded frame encodes to a line that decodes to the same frame.
    char out[32];
    const std::size_t n = nav::can::encode_slcan_frame(m.frame, out);
    if (n == 0 || n > sizeof out || out[n - 1] != '\r') std::abort();
    const nav::can::SlcanMessage back = nav::can::decode_slcan_line(std::string_view(out, n - 1));
    if (back.kind != SlcanKind::frame || !(back.frame == m.frame)) std::abort();
  });
  // Every line on its own too (a splitter is not the only caller).
  (void)nav::can::decode_slcan_line(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
