#include "nav/can/lossy_bus.hpp"

namespace nav::can {

bool LossyBus::drop(double fraction) noexcept {
  if (fraction <= 0.0) return false;
  // xorshift64*: deterministic per seed, no allocation.
  state_ ^= state_ >> 12;
  state_ ^= state_ << 25;
  state_ ^= state_ >> 27;
  const std::uint64_t r = state_ * 0x2545F4914F6CDD1DULL;
  const bool d = static_cast<double>(r >> 11) * 0x1.0p-53 < fraction;
  if (d) ++dropped_;
  return d;
}

SendStatus LossyBus::try_send(const CanFrame& frame) noexcept {
  if (drop(options_.drop_sent)) return is_valid(frame) ? SendStatus::ok : SendStatus::invalid;
  return inner_.try_send(frame);
}

void LossyBus::poll(Duration timeout, RxBatch& out) noexcept {
  inner_.poll(timeout, out);
  // A full batch thinned out is no longer full: say there may be more behind it.
  out.more = out.more || out.full();
  std::size_t kept = 0;
  for (std::size_t i = 0; i < out.frame_count; ++i) {
    if (!drop(options_.drop_received)) out.frames[kept++] = out.frames[i];
  }
  out.frame_count = kept;
}

}  // namespace nav::can
