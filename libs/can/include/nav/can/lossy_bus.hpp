#pragma once
// Fault injection for tests and bench runs: wraps a bus and silently drops a fraction of the
// frames in each direction (a dropped send still reports ok, like a frame lost on the wire).

#include <cstdint>
#include <memory>

#include "nav/can/bus.hpp"

namespace nav::can {

struct LossOptions {
  double drop_sent = 0.0;      ///< fraction 0..1 of sent frames dropped
  double drop_received = 0.0;  ///< fraction 0..1 of received frames dropped
  std::uint64_t seed = 1;
};

class LossyBus final : public Bus {
 public:
  LossyBus(Bus& inner, const LossOptions& options)
      : inner_(inner), options_(options), state_(options.seed | 1) {}
  SendStatus try_send(const CanFrame& frame) noexcept override;
  void poll(Duration timeout, RxBatch& out) noexcept override;
  int fd() const noexcept override { return inner_.fd(); }
  const std::string& name() const noexcept override { return inner_.name(); }
  std::uint64_t dropped() const { return dropped_; }

 private:
  bool drop(double fraction) noexcept;
  Bus& inner_;
  LossOptions options_;
  std::uint64_t state_;
  std::uint64_t dropped_ = 0;
};

}  // namespace nav::can
