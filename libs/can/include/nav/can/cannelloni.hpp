#pragma once
// CAN over UDP in the cannelloni format, version 2, so a real `cannelloni -I can0 -R HOST -r
// PORT -l PORT` bridge on the robot talks to us (and nav-sim talks to nav-run on one machine).
//
// Datagram: version (1 byte, = 2), op code (1, DATA = 0), sequence number (1), frame count
// (2, big-endian), then per frame: can_id (4, big-endian, Linux flag bits: 0x80000000 extended,
// 0x40000000 RTR, 0x20000000 error frame), len (1; bit 7 marks CAN FD), [flags (1), FD only],
// data (len bytes; none for RTR frames).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "nav/can/bus.hpp"

namespace nav::can {

constexpr std::uint8_t kCannelloniVersion = 2;
constexpr std::uint8_t kCannelloniOpData = 0;
constexpr std::size_t kCannelloniHeaderSize = 5;

/// Why a datagram was rejected.
enum class CannelloniStatus : int {
  ok = 0,
  too_short = 1,         ///< shorter than the 5-byte header
  bad_version = 2,       ///< version byte is not 2
  bad_op_code = 3,       ///< not a DATA packet (ACK/NACK are SCTP-only)
  truncated_header = 4,  ///< a frame's can_id/len runs past the datagram
  truncated_data = 5,    ///< a frame's data runs past the datagram
  bad_length = 6,        ///< a classic frame with len > 8
  fd_unsupported = 7,    ///< a CAN FD frame (we speak classic CAN only)
  trailing_bytes = 8,    ///< bytes left after `count` frames
  too_many_frames = 9,   ///< more frames than the output span holds
  error_frame = 10,      ///< (per frame) an error frame: reported as a bus event, not a frame
  too_large = 11,        ///< a datagram larger than the 2048-byte receive buffer (not decoded)
};
constexpr std::size_t kCannelloniMaxDatagram = 2048;
const char* to_string(CannelloniStatus status);

/// Linux can_id word (id plus EFF/RTR flags) of a frame, as cannelloni puts it on the wire.
std::uint32_t linux_can_id(const CanFrame& frame);

/// Encodes `frames` into one datagram in `out`; returns its size, 0 if `out` is too small or
/// a frame is invalid.
std::size_t encode_cannelloni(std::span<const CanFrame> frames, std::uint8_t sequence,
                              std::span<std::uint8_t> out);

struct CannelloniDecoded {
  CannelloniStatus status = CannelloniStatus::ok;
  std::size_t frame_count = 0;         ///< frames written to the output span
  std::size_t error_frame_count = 0;   ///< error frames seen (not written)
  std::uint32_t last_error_class = 0;  ///< can_id error-class bits of the last error frame
  std::uint8_t sequence = 0;
};

/// Decodes one datagram into `frames` (timestamps left at `time`). On any error nothing is
/// guaranteed about `frames` and status says why.
CannelloniDecoded decode_cannelloni(std::span<const std::uint8_t> datagram,
                                    std::span<CanFrame> frames, MonoTime time = {});

struct UdpOptions {
  std::string remote_host = "127.0.0.1";
  std::uint16_t remote_port = 20000;
  std::uint16_t local_port = 20000;  ///< cannelloni's -l; defaults to the remote port
  std::string name = "udp0";
};

/// A UDP socket bound to local_port that sends one frame per datagram to the remote (no
/// batching delay: a control cycle's setpoints leave at once) and accepts datagrams only from
/// the remote host, like cannelloni. Sequence numbers that skip (after the first datagram) are
/// reported as `sequence_gap` events (detail: datagrams missing; a repeated or older number is
/// not a gap). Throws nav::Error on set-up failure.
std::unique_ptr<Bus> open_udp(const UdpOptions& options);

}  // namespace nav::can
