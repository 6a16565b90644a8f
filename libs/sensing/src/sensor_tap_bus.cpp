#include "nav/sensing/sensor_tap_bus.hpp"

namespace nav::sensing {

void SensorTapBus::poll(can::Duration timeout, can::RxBatch& out) noexcept {
  inner_.poll(timeout, out);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < out.frame_count; ++i) {
    const can::CanFrame& f = out.frames[i];
    if (!codec_.is_sensor_frame(f)) {
      out.frames[kept++] = f;
      continue;
    }
    Message m;
    if (codec_.decode(f, m) != CanDecodeStatus::message) continue;  // counted by the codec
    if (count_ == kInbox) {  // keep the newest: drop the oldest
      head_ = (head_ + 1) % kInbox;
      --count_;
      ++overflowed_;
    }
    inbox_[(head_ + count_) % kInbox] = m;
    ++count_;
  }
  out.frame_count = kept;
}

std::size_t SensorTapBus::take(std::span<Message> out) noexcept {
  std::size_t n = 0;
  while (n < out.size() && count_ > 0) {
    out[n++] = inbox_[head_];
    head_ = (head_ + 1) % kInbox;
    --count_;
  }
  return n;
}

}  // namespace nav::sensing
