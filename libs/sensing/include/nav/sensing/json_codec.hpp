#pragma once
// The UDP messages: one JSON object per datagram (docs/sensing.md has the schema). A small
// strict parser for this flat schema, written for the control cycle: no allocation, no
// exceptions, bounded work (the input length). nlohmann-json is not used here because it
// allocates while parsing.
//
//   {"type":"pose","t":12.345,"x":1500,"y":1000,"theta":0.52,"sigma_xy":5,"sigma_theta":0.01}
//   {"type":"robots","age":0.08,"robots":[{"id":1,"x":2200,"y":900,"radius":160,"vx":300,"vy":0}]}
//
// Exactly one of "t" (seconds on this computer's CLOCK_MONOTONIC, the clock of nav-run's
// std::chrono::steady_clock) and "age" (seconds between the measurement and the datagram's
// reception). Units mm, mm/s, rad, s. Unknown or repeated keys are errors.

#include <cstddef>
#include <cstdint>

#include "nav/sensing/messages.hpp"

namespace nav::sensing {

enum class JsonError : std::uint8_t {
  none = 0,
  syntax = 1,         ///< not JSON (or not the subset this schema uses)
  not_an_object = 2,  ///< the datagram is not one JSON object
  unknown_key = 3,    ///< a key this message type does not have
  duplicate_key = 4,
  missing_key = 5,      ///< type, t/age, x, y, sigma_xy, robots, radius, …
  wrong_type = 6,       ///< a string where a number belongs, …
  bad_value = 7,        ///< out of range: σ <= 0, radius <= 0, id not an integer, non-finite
  unknown_type = 8,     ///< "type" is not "pose" or "robots"
  too_many_robots = 9,  ///< more than kMaxRobots
  trailing_data = 10,   ///< something after the object
  too_long = 11,        ///< the datagram did not fit the receive buffer
  both_times = 12,      ///< both "t" and "age", or neither
};
const char* to_string(JsonError error);

struct JsonParseResult {
  JsonError error = JsonError::none;
  std::size_t offset = 0;  ///< byte offset where the problem was found
  bool ok() const { return error == JsonError::none; }
};

/// Parses one datagram into `out`. `receive_s` (the monotonic time of reception) turns "age"
/// into a time. `out` is unspecified when the result is not ok.
JsonParseResult parse_json_message(const char* data, std::size_t size, double receive_s,
                                   Message& out) noexcept;

/// Writes `message` as one JSON object with "t" into `out` (no terminating NUL); returns its
/// length, 0 when `capacity` is too small or the kind is none. Non-allocating; the simulated
/// sensors and tests send what this writes.
std::size_t format_json_message(const Message& message, char* out, std::size_t capacity) noexcept;

}  // namespace nav::sensing
