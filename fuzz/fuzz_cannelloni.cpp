// decode_cannelloni: UDP datagrams from the network (cannelloni v2). Input: 1 byte of output
// capacity (0..63 frames), then the datagram.
#include <array>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "nav/can/cannelloni.hpp"

using nav::can::CanFrame;
using nav::can::CannelloniStatus;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  std::array<CanFrame, 64> frames{};
  const std::size_t capacity = data[0] % frames.size();
  const std::span<const std::uint8_t> datagram(data + 1, size - 1);
  const auto decoded =
      nav::can::decode_cannelloni(datagram, std::span<CanFrame>(frames.data(), capacity));
  if (decoded.frame_count > capacity) std::abort();
  if (decoded.status != CannelloniStatus::ok) return 0;
  for (std::size_t i = 0; i < decoded.frame_count; ++i) {
    if (!nav::can::is_valid(frames[i])) std::abort();
  }
  // Accepted frames survive an encode / decode round trip unchanged.
  std::array<std::uint8_t, 2048> wire{};
  const std::size_t n = nav::can::encode_cannelloni(
      std::span<const CanFrame>(frames.data(), decoded.frame_count), decoded.sequence, wire);
  if (n == 0) std::abort();
  std::array<CanFrame, 64> back{};
  const auto again = nav::can::decode_cannelloni(std::span<const std::uint8_t>(wire.data(), n),
                                                 std::span<CanFrame>(back.data(), capacity));
  if (again.status != CannelloniStatus::ok || again.frame_count != decoded.frame_count ||
      again.sequence != decoded.sequence)
    std::abort();
  for (std::size_t i = 0; i < decoded.frame_count; ++i) {
    if (!(back[i] == frames[i])) std::abort();
  }
  return 0;
}
