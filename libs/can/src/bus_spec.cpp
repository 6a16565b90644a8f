#include "nav/can/bus_spec.hpp"

#include <charconv>

#include "nav/core/error.hpp"

namespace nav::can {
namespace {

constexpr const char* kForms =
    "expected socketcan:IFACE, slcan:TTY[@BAUD][,bitrate=N], udp:HOST:PORT[:LOCALPORT], "
    "log:FILE or sim";

[[noreturn]] void bad(std::string_view text, const std::string& why) {
  throw Error("bad bus '" + std::string(text) + "': " + why);
}

std::uint32_t parse_uint(std::string_view text, std::string_view s, const char* what,
                         std::uint32_t min, std::uint32_t max) {
  std::uint32_t v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size() || v < min || v > max) {
    bad(text, std::string(what) + " must be a whole number " + std::to_string(min) + ".." +
                  std::to_string(max) + ", got '" + std::string(s) + "'");
  }
  return v;
}

}  // namespace

const char* to_string(BusKind kind) {
  switch (kind) {
    case BusKind::socketcan:
      return "socketcan";
    case BusKind::slcan:
      return "slcan";
    case BusKind::udp:
      return "udp";
    case BusKind::log:
      return "log";
    case BusKind::sim:
      return "sim";
  }
  return "?";
}

BusSpec parse_bus_spec(std::string_view text) {
  BusSpec spec;
  spec.text = std::string(text);
  if (text == "sim") {
    spec.kind = BusKind::sim;
    return spec;
  }
  const std::size_t colon = text.find(':');
  if (colon == std::string_view::npos) bad(text, kForms);
  const std::string_view scheme = text.substr(0, colon);
  const std::string_view rest = text.substr(colon + 1);
  if (scheme == "socketcan") {
    if (rest.empty()) bad(text, "missing interface name, e.g. socketcan:can0");
    if (rest.size() > 15) bad(text, "interface names have at most 15 characters");
    spec.kind = BusKind::socketcan;
    spec.socketcan.interface = std::string(rest);
    return spec;
  }
  if (scheme == "slcan") {
    spec.kind = BusKind::slcan;
    std::string_view tty = rest;
    std::string_view options;
    if (const std::size_t comma = tty.find(','); comma != std::string_view::npos) {
      options = tty.substr(comma + 1);
      tty = tty.substr(0, comma);
    }
    if (const std::size_t at = tty.rfind('@'); at != std::string_view::npos) {
      spec.slcan.tty_baud = parse_uint(text, tty.substr(at + 1), "tty baud rate", 1, 4000000);
      tty = tty.substr(0, at);
    }
    if (tty.empty()) bad(text, "missing tty path, e.g. slcan:/dev/ttyACM0");
    spec.slcan.tty = std::string(tty);
    while (!options.empty()) {
      const std::size_t comma = options.find(',');
      const std::string_view opt = options.substr(0, comma);
      options = comma == std::string_view::npos ? std::string_view{} : options.substr(comma + 1);
      if (opt.substr(0, 8) == "bitrate=") {
        spec.slcan.bitrate = parse_uint(text, opt.substr(8), "bitrate", 1, 1000000);
        if (slcan_bitrate_code(spec.slcan.bitrate) < 0) {
          bad(text,
              "bitrate must be one of 10000, 20000, 50000, 100000, 125000, 250000, "
              "500000, 800000, 1000000");
        }
      } else {
        bad(text, "unknown slcan option '" + std::string(opt) + "': expected bitrate=N");
      }
    }
    return spec;
  }
  if (scheme == "udp") {
    spec.kind = BusKind::udp;
    const std::size_t c1 = rest.find(':');
    if (c1 == std::string_view::npos || c1 == 0) {
      bad(text, "expected udp:HOST:PORT[:LOCALPORT], e.g. udp:127.0.0.1:20000");
    }
    spec.udp.remote_host = std::string(rest.substr(0, c1));
    std::string_view ports = rest.substr(c1 + 1);
    const std::size_t c2 = ports.find(':');
    spec.udp.remote_port =
        static_cast<std::uint16_t>(parse_uint(text, ports.substr(0, c2), "port", 1, 65535));
    spec.udp.local_port = c2 == std::string_view::npos
                              ? spec.udp.remote_port
                              : static_cast<std::uint16_t>(
                                    parse_uint(text, ports.substr(c2 + 1), "local port", 1, 65535));
    return spec;
  }
  if (scheme == "log") {
    if (rest.empty()) bad(text, "missing file, e.g. log:run.log");
    spec.kind = BusKind::log;
    spec.log.path = std::string(rest);
    return spec;
  }
  bad(text, "unknown bus type '" + std::string(scheme) + "'; " + kForms);
}

std::unique_ptr<Bus> open_bus(const BusSpec& spec) {
  switch (spec.kind) {
    case BusKind::socketcan:
      return open_socketcan(spec.socketcan);
    case BusKind::slcan:
      return open_slcan(spec.slcan);
    case BusKind::udp:
      return open_udp(spec.udp);
    case BusKind::log:
      return std::make_unique<LogReplayBus>(spec.log);
    case BusKind::sim:
      break;
  }
  throw Error("bus 'sim' runs in-process with the simulated drives; it has no device to open");
}

}  // namespace nav::can
