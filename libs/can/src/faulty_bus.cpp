#include "nav/can/faulty_bus.hpp"

#include <algorithm>
#include <utility>

namespace nav::can {

namespace {
std::uint64_t splitmix64(std::uint64_t x) {  // neighbouring seeds give unrelated streams
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}
}  // namespace

FaultyBus::FaultyBus(Bus& inner, FaultOptions options)
    : inner_(inner), options_(std::move(options)), state_(splitmix64(options_.seed) | 1) {}

double FaultyBus::uniform() noexcept {
  // xorshift64*: deterministic per seed, no allocation.
  state_ ^= state_ >> 12;
  state_ ^= state_ << 25;
  state_ ^= state_ >> 27;
  return static_cast<double>((state_ * 0x2545F4914F6CDD1DULL) >> 11) * 0x1.0p-53;
}

void FaultyBus::corrupt(CanFrame& f) noexcept {
  ++counts_.corrupted;
  const std::size_t id_bits = f.extended ? 29 : 11;
  const std::size_t data_bits = f.rtr ? 0 : 8 * static_cast<std::size_t>(f.dlc);
  const auto bit = static_cast<std::size_t>(uniform() * static_cast<double>(id_bits + data_bits));
  if (bit < id_bits) {
    f.id ^= std::uint32_t{1} << bit;
  } else {
    const std::size_t b = bit - id_bits;
    f.data[b / 8] = static_cast<std::uint8_t>(f.data[b / 8] ^ (1u << (b % 8)));
  }
}

void FaultyBus::send_due(MonoTime t) noexcept {
  // Due times never decrease along the queue: release its due head.
  std::size_t released = 0;
  while (released < held_sent_count_ && held_sent_[released].due <= t) {
    inner_.try_send(held_sent_[released++].frame);  // a late frame that fails is lost
  }
  for (std::size_t i = released; i < held_sent_count_; ++i)
    held_sent_[i - released] = held_sent_[i];
  held_sent_count_ -= released;
}

SendStatus FaultyBus::try_send(const CanFrame& frame) noexcept {
  if (!is_valid(frame)) return SendStatus::invalid;
  if (bus_off_) return SendStatus::bus_off;
  const MonoTime t = now();
  send_due(t);
  const FaultRates& r = options_.sent;
  if (hit(r.drop)) {
    ++counts_.dropped;
    return SendStatus::ok;
  }
  CanFrame f = frame;
  if (hit(r.corrupt)) corrupt(f);
  // Late frames stay in order (CAN never reorders one sender's frames): while one is held,
  // every later frame queues behind it.
  const bool late = hit(r.delay);
  if ((late || held_sent_count_ > 0) && held_sent_count_ < kMaxHeld) {
    MonoTime due = late ? t + from_seconds(uniform() * r.max_delay_s) : t;
    if (held_sent_count_ > 0) due = std::max(due, held_sent_[held_sent_count_ - 1].due);
    counts_.delayed += late;
    held_sent_[held_sent_count_++] = {f, due};
    return SendStatus::ok;
  }
  const SendStatus s = inner_.try_send(f);
  if (s == SendStatus::ok && hit(r.duplicate)) {
    ++counts_.duplicated;
    inner_.try_send(f);
  }
  return s;
}

void FaultyBus::poll(Duration timeout, RxBatch& out) noexcept {
  const MonoTime before = now();
  send_due(before);
  inner_.poll(timeout, out);
  const MonoTime t = now();
  const FaultRates& r = options_.received;
  // Rebuild the batch in place: frames only ever leave it or are duplicated into spare room.
  std::array<CanFrame, RxBatch::kMaxFrames> in{};
  const std::size_t n = out.frame_count;
  out.more = out.more || out.full();  // dropped frames must not hide a full batch
  for (std::size_t i = 0; i < n; ++i) in[i] = out.frames[i];
  out.frame_count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    CanFrame f = in[i];
    if (blocking_ && (f.id & block_mask_) == (block_match_ & block_mask_)) {
      ++counts_.blocked;
      continue;
    }
    if (hit(r.drop)) {
      ++counts_.dropped;
      continue;
    }
    if (hit(r.corrupt)) corrupt(f);
    const bool late = hit(r.delay);
    if ((late || held_received_count_ > 0) && held_received_count_ < kMaxHeld) {
      // Late from when it was on the wire (its stamp), not from this poll.
      MonoTime due = late ? f.time + from_seconds(uniform() * r.max_delay_s) : f.time;
      if (held_received_count_ > 0) {
        due = std::max(due, held_received_[held_received_count_ - 1].due);
      }
      counts_.delayed += late;
      held_received_[held_received_count_++] = {f, due};
    } else {
      out.push_frame(f);
      if (hit(r.duplicate)) {
        ++counts_.duplicated;
        out.push_frame(f);
      }
    }
  }
  // Held frames that are due by now arrive, in order, stamped with their late arrival.
  std::size_t released = 0;
  while (released < held_received_count_ && held_received_[released].due <= t && !out.full()) {
    CanFrame f = held_received_[released].frame;
    f.time = held_received_[released++].due;
    out.push_frame(f);
  }
  for (std::size_t i = released; i < held_received_count_; ++i) {
    held_received_[i - released] = held_received_[i];
  }
  held_received_count_ -= released;
  if (bus_off_pending_) out.push_event(BusEventKind::bus_off, 0, t);
  if (restart_pending_) out.push_event(BusEventKind::restarted, 0, t);
  bus_off_pending_ = restart_pending_ = false;
}

void FaultyBus::set_bus_off(bool off) noexcept {
  if (off == bus_off_) return;
  bus_off_ = off;
  bus_off_pending_ = off;
  restart_pending_ = !off;
}

void FaultyBus::block_received(std::uint32_t match, std::uint32_t mask) noexcept {
  blocking_ = true;
  block_match_ = match;
  block_mask_ = mask;
}

}  // namespace nav::can
