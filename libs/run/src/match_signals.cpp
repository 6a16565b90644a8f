#include "nav/run/match_signals.hpp"

#include <cctype>

#include "nav/core/error.hpp"

namespace nav::run {

bool FrameMatch::matches(const can::CanFrame& frame) const noexcept {
  if (frame.id != id || frame.extended != extended || frame.rtr) return false;
  if (frame.dlc < data_size) return false;
  for (std::size_t i = 0; i < data_size; ++i) {
    if (frame.data[i] != data[i]) return false;
  }
  return true;
}

FrameMatch parse_frame_match(const std::string& text, const std::string& what) {
  const auto bad = [&](const std::string& why) {
    return Error(what + " '" + text + "': " + why +
                 " (expected ID#DATA as for cansend: 3 hex digits for an 11-bit identifier, 8 "
                 "for a 29-bit one, then 0-8 data bytes in hex, e.g. 0F0#01)");
  };
  const std::size_t hash = text.find('#');
  if (hash == std::string::npos) throw bad("no '#'");
  const std::string id = text.substr(0, hash), data = text.substr(hash + 1);
  const auto hex = [](const std::string& s) {
    for (const char c : s) {
      if (!std::isxdigit(static_cast<unsigned char>(c))) return false;
    }
    return !s.empty();
  };
  if ((id.size() != 3 && id.size() != 8) || !hex(id)) throw bad("bad identifier");
  FrameMatch m;
  m.extended = id.size() == 8;
  m.id = static_cast<std::uint32_t>(std::stoul(id, nullptr, 16));
  if ((!m.extended && m.id > 0x7FF) || (m.extended && m.id > 0x1FFFFFFF)) {
    throw bad("identifier out of range");
  }
  if (data.size() % 2 != 0 || data.size() > 16 || (!data.empty() && !hex(data))) {
    throw bad("bad data");
  }
  m.data_size = data.size() / 2;
  for (std::size_t i = 0; i < m.data_size; ++i) {
    m.data[i] = static_cast<std::uint8_t>(std::stoul(data.substr(2 * i, 2), nullptr, 16));
  }
  return m;
}

void MatchSignalBus::poll(can::Duration timeout, can::RxBatch& out) noexcept {
  inner_.poll(timeout, out);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < out.frame_count; ++i) {
    const can::CanFrame& f = out.frames[i];
    if (start_ && start_->matches(f)) {
      start_seen_ = true;
    } else if (estop_ && estop_->matches(f)) {
      estop_seen_ = true;
    } else {
      out.frames[kept++] = f;
    }
  }
  out.frame_count = kept;
}

}  // namespace nav::run
