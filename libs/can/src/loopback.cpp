#include "nav/can/loopback.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <mutex>
#include <vector>

#include "nav/core/error.hpp"

namespace nav::can {
namespace {

// One direction: a ring plus an eventfd that counts queued frames.
class Channel {
 public:
  explicit Channel(std::size_t capacity) : ring_(capacity) {
    efd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
    if (efd_ < 0) throw Error(std::string("loopback bus: eventfd failed: ") + std::strerror(errno));
  }
  ~Channel() { ::close(efd_); }
  Channel(const Channel&) = delete;
  Channel& operator=(const Channel&) = delete;

  bool push(const CanFrame& f) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (count_ == ring_.size()) return false;
    ring_[(head_ + count_) % ring_.size()] = f;
    ++count_;
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t n = ::write(efd_, &one, sizeof one);
    return true;
  }

  void drain(RxBatch& out) {
    std::lock_guard<std::mutex> lock(mutex_);
    while (count_ > 0 && !out.full()) {
      out.push_frame(ring_[head_]);
      head_ = (head_ + 1) % ring_.size();
      --count_;
    }
    // Re-arm the eventfd to the number still queued.
    std::uint64_t value = 0;
    [[maybe_unused]] const ssize_t r = ::read(efd_, &value, sizeof value);
    if (count_ > 0) {
      const std::uint64_t left = count_;
      [[maybe_unused]] const ssize_t w = ::write(efd_, &left, sizeof left);
    }
  }

  int fd() const { return efd_; }

 private:
  std::mutex mutex_;
  std::vector<CanFrame> ring_;
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  int efd_ = -1;
};

class LoopbackEnd final : public Bus {
 public:
  LoopbackEnd(std::shared_ptr<Channel> rx, std::shared_ptr<Channel> tx, std::string name,
              std::function<MonoTime()> clock)
      : rx_(std::move(rx)), tx_(std::move(tx)), name_(std::move(name)), clock_(std::move(clock)) {}

  SendStatus try_send(const CanFrame& frame) noexcept override {
    if (!is_valid(frame)) return SendStatus::invalid;
    CanFrame f = frame;
    f.time = clock_ ? clock_() : MonoClock::now();
    return tx_->push(f) ? SendStatus::ok : SendStatus::would_block;
  }

  void poll(Duration timeout, RxBatch& out) noexcept override {
    out.clear();
    if (timeout > Duration::zero()) {
      pollfd p{rx_->fd(), POLLIN, 0};
      const auto ms = std::chrono::ceil<std::chrono::milliseconds>(timeout).count();
      ::poll(&p, 1, static_cast<int>(ms));
    }
    rx_->drain(out);
  }

  int fd() const noexcept override { return rx_->fd(); }
  const std::string& name() const noexcept override { return name_; }

 private:
  std::shared_ptr<Channel> rx_;
  std::shared_ptr<Channel> tx_;
  std::string name_;
  std::function<MonoTime()> clock_;
};

}  // namespace

std::pair<std::unique_ptr<Bus>, std::unique_ptr<Bus>> make_loopback_pair(
    const LoopbackOptions& options) {
  auto a_to_b = std::make_shared<Channel>(options.capacity);
  auto b_to_a = std::make_shared<Channel>(options.capacity);
  return {std::make_unique<LoopbackEnd>(b_to_a, a_to_b, "sim0", options.clock),
          std::make_unique<LoopbackEnd>(a_to_b, b_to_a, "sim1", options.clock)};
}

}  // namespace nav::can
