#pragma once
// `--bus` specifications:
//   socketcan:IFACE                    SocketCAN (the robot), e.g. socketcan:can0
//   slcan:TTY[@BAUD][,bitrate=N]       SLCAN adapter, e.g. slcan:/dev/ttyACM0@115200,bitrate=500000
//   udp:HOST:PORT[:LOCALPORT]          cannelloni v2 peer at HOST:PORT, bound to LOCALPORT
//                                      (default: PORT, as cannelloni's -r/-l defaults)
//   log:FILE                           replay a candump -L log
//   sim                                in-process simulated drives (nav-run builds the pair)

#include <memory>
#include <string>
#include <string_view>

#include "nav/can/bus.hpp"
#include "nav/can/candump_log.hpp"
#include "nav/can/cannelloni.hpp"
#include "nav/can/slcan.hpp"
#include "nav/can/socketcan.hpp"

namespace nav::can {

enum class BusKind : int {
  socketcan = 0,
  slcan = 1,
  udp = 2,
  log = 3,
  sim = 4,
};
const char* to_string(BusKind kind);

struct BusSpec {
  BusKind kind = BusKind::sim;
  std::string text;  ///< as given, for messages
  SocketCanOptions socketcan;
  SlcanOptions slcan;
  UdpOptions udp;
  LogReplayOptions log;
};

/// Parses a spec; throws nav::Error ("bad bus 'TEXT': what is wrong; expected …") on bad input,
/// which the tools report with exit code 2.
BusSpec parse_bus_spec(std::string_view text);

/// Opens a real backend. `sim` has no standalone backend (the simulator lives in the caller's
/// process: use make_loopback_pair) and throws, as do backends that fail to open.
std::unique_ptr<Bus> open_bus(const BusSpec& spec);

}  // namespace nav::can
