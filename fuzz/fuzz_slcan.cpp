// SLCAN: the byte stream from a serial adapter, split into lines and decoded.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "nav/can/slcan.hpp"

using nav::can::SlcanKind;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  nav::can::SlcanLineSplitter splitter;
  splitter.feed(reinterpret_cast<const char*>(data), size, [](std::string_view line, bool) {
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
