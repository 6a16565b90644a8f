#pragma once
// Small POSIX helpers shared by the descriptor-based backends.

#include <poll.h>
#include <unistd.h>

#include <chrono>

#include "nav/can/frame.hpp"

namespace nav::can::detail {

/// Waits until `fd` is readable or `timeout` passes; returns poll's revents (0 on timeout).
inline short wait_readable(int fd, Duration timeout) {
  pollfd p{fd, POLLIN, 0};
  int ms = 0;
  if (timeout > Duration::zero()) {
    ms = static_cast<int>(std::chrono::ceil<std::chrono::milliseconds>(timeout).count());
  }
  const int r = ::poll(&p, 1, ms);
  return r > 0 ? p.revents : 0;
}

/// Owns a descriptor.
class UniqueFd {
 public:
  UniqueFd() = default;
  explicit UniqueFd(int fd) : fd_(fd) {}
  ~UniqueFd() {
    if (fd_ >= 0) ::close(fd_);
  }
  UniqueFd(UniqueFd&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  UniqueFd& operator=(UniqueFd&& o) noexcept {
    if (this != &o) {
      if (fd_ >= 0) ::close(fd_);
      fd_ = o.fd_;
      o.fd_ = -1;
    }
    return *this;
  }
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;
  int get() const { return fd_; }

 private:
  int fd_ = -1;
};

}  // namespace nav::can::detail
