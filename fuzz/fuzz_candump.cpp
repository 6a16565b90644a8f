// candump -L logs (log:FILE replay, recorded logs): read_candump_log on the whole input as a
// file, and parse_candump_line on each line with a format/parse round trip.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "fuzz_support.hpp"
#include "nav/can/candump_log.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::size_t from = 0;
  while (from <= text.size()) {
    std::size_t to = text.find('\n', from);
    if (to == std::string_view::npos) to = text.size();
    nav::can::LogRecord record;
    const char* reason = nullptr;
    if (nav::can::parse_candump_line(text.substr(from, to - from), record, &reason)) {
      if (!nav::can::is_valid(record.frame)) std::abort();
      if (record.interface.size() <= 16) {  // LogWriter writes at most 16 characters
        char line[160];
        const std::size_t n = nav::can::LogWriter::format_line(
            record.wall_us, record.interface, record.frame, line, record.error_frame);
        nav::can::LogRecord back;
        if (!nav::can::parse_candump_line(std::string_view(line, n), back, &reason) ||
            back.wall_us != record.wall_us || back.interface != record.interface ||
            back.error_frame != record.error_frame || !(back.frame == record.frame))
          std::abort();
      }
    } else if (reason == nullptr) {
      std::abort();
    }
    from = to + 1;
  }
  const std::string path = nav::fuzz::input_file("candump.log", data, size);
  nav::fuzz::expect_only_nav_errors([&] { (void)nav::can::read_candump_log(path); });
  return 0;
}
