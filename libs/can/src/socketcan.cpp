#include "nav/can/socketcan.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

#include "fd_util.hpp"
#include "nav/core/error.hpp"

namespace nav::can {
namespace {

// Converts a kernel (CLOCK_REALTIME) receive stamp to the monotonic clock by the current offset
// between the two clocks; good to microseconds, and immune to later wall-clock jumps.
MonoTime to_monotonic(const timeval& tv) {
  timespec real{};
  ::clock_gettime(CLOCK_REALTIME, &real);
  const MonoTime mono_now = MonoClock::now();
  const auto real_now = std::chrono::seconds(real.tv_sec) + std::chrono::nanoseconds(real.tv_nsec);
  const auto stamp = std::chrono::seconds(tv.tv_sec) + std::chrono::microseconds(tv.tv_usec);
  return mono_now - std::chrono::duration_cast<Duration>(real_now - stamp);
}

class SocketCanBus final : public Bus {
 public:
  SocketCanBus(detail::UniqueFd fd, std::string name)
      : fd_(std::move(fd)), name_(std::move(name)) {}

  SendStatus try_send(const CanFrame& frame) noexcept override {
    if (!is_valid(frame)) return SendStatus::invalid;
    can_frame cf{};
    cf.can_id = frame.id;
    if (frame.extended) cf.can_id |= CAN_EFF_FLAG;
    if (frame.rtr) cf.can_id |= CAN_RTR_FLAG;
    cf.can_dlc = frame.dlc;
    std::memcpy(cf.data, frame.data.data(), frame.dlc);
    const ssize_t w = ::send(fd_.get(), &cf, sizeof cf, MSG_DONTWAIT);
    if (w == static_cast<ssize_t>(sizeof cf)) return SendStatus::ok;
    if (w < 0) {
      // ENOBUFS: the interface queue (txqueuelen) is full; the classic SocketCAN "try later".
      if (errno == ENOBUFS || errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) {
        return SendStatus::would_block;
      }
      if (errno == ENETDOWN || errno == ENXIO) return SendStatus::bus_off;
    }
    return SendStatus::io_error;
  }

  void poll(Duration timeout, RxBatch& out) noexcept override {
    out.clear();
    const short revents = detail::wait_readable(fd_.get(), timeout);
    if ((revents & (POLLERR | POLLHUP | POLLNVAL)) != 0 && (revents & POLLIN) == 0) {
      out.push_event(BusEventKind::device_lost, 0, MonoClock::now());
      return;
    }
    while (!out.full()) {
      can_frame cf{};
      alignas(
          cmsghdr) char control[CMSG_SPACE(sizeof(timeval)) + CMSG_SPACE(sizeof(std::uint32_t))];
      iovec iov{&cf, sizeof cf};
      msghdr msg{};
      msg.msg_iov = &iov;
      msg.msg_iovlen = 1;
      msg.msg_control = control;
      msg.msg_controllen = sizeof control;
      const ssize_t r = ::recvmsg(fd_.get(), &msg, MSG_DONTWAIT);
      if (r < 0) {
        if (errno == ENETDOWN) out.push_event(BusEventKind::bus_off, 0, MonoClock::now());
        return;
      }
      if (r != static_cast<ssize_t>(sizeof cf)) continue;
      MonoTime t = MonoClock::now();
      for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
        if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMP) {
          timeval tv{};
          std::memcpy(&tv, CMSG_DATA(c), sizeof tv);
          t = to_monotonic(tv);
        } else if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
          std::uint32_t dropped = 0;
          std::memcpy(&dropped, CMSG_DATA(c), sizeof dropped);
          if (dropped != dropped_) {
            out.push_event(BusEventKind::rx_overflow, dropped - dropped_, t);
            dropped_ = dropped;
          }
        }
      }
      if ((cf.can_id & CAN_ERR_FLAG) != 0) {
        report_error(cf, t, out);
        continue;
      }
      CanFrame f;
      f.extended = (cf.can_id & CAN_EFF_FLAG) != 0;
      f.rtr = (cf.can_id & CAN_RTR_FLAG) != 0;
      f.id = cf.can_id & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
      f.dlc = cf.can_dlc > CAN_MAX_DLEN ? CAN_MAX_DLEN : cf.can_dlc;
      std::memcpy(f.data.data(), cf.data, f.dlc);
      f.time = t;
      out.push_frame(f);
    }
  }

  int fd() const noexcept override { return fd_.get(); }
  const std::string& name() const noexcept override { return name_; }

 private:
  static void report_error(const can_frame& cf, MonoTime t, RxBatch& out) {
    const std::uint32_t cls = cf.can_id & CAN_ERR_MASK;
    out.push_event(BusEventKind::error_frame, cls, t);
    if ((cls & CAN_ERR_BUSOFF) != 0) out.push_event(BusEventKind::bus_off, cls, t);
    if ((cls & CAN_ERR_RESTARTED) != 0) out.push_event(BusEventKind::restarted, cls, t);
    if ((cls & CAN_ERR_CRTL) != 0) {
      const std::uint8_t ctrl = cf.data[1];
      if ((ctrl & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0) {
        out.push_event(BusEventKind::error_passive, ctrl, t);
      } else if ((ctrl & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0) {
        out.push_event(BusEventKind::error_warning, ctrl, t);
      }
      if ((ctrl & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) != 0) {
        out.push_event(BusEventKind::rx_overflow, 0, t);
      }
    }
  }

  detail::UniqueFd fd_;
  std::string name_;
  std::uint32_t dropped_ = 0;
};

}  // namespace

std::unique_ptr<Bus> open_socketcan(const SocketCanOptions& options) {
  const std::string where = "socketcan:" + options.interface;
  if (options.interface.empty() || options.interface.size() >= IFNAMSIZ) {
    throw Error(where + ": interface name must be 1.." + std::to_string(IFNAMSIZ - 1) +
                " characters");
  }
  detail::UniqueFd fd(::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW));
  if (fd.get() < 0) {
    const int e = errno;
    if (e == EAFNOSUPPORT || e == EPROTONOSUPPORT) {
      throw Error(where + ": this kernel has no SocketCAN support (socket(PF_CAN, SOCK_RAW, " +
                  "CAN_RAW): " + std::strerror(e) +
                  "); load the can and can_raw modules, or use slcan:TTY or udp:HOST:PORT");
    }
    throw Error(where + ": cannot open a CAN_RAW socket: " + std::strerror(e));
  }
  if (!options.filters.empty()) {
    std::vector<can_filter> filters;
    for (const CanFilter& f : options.filters) {
      can_filter k{};
      k.can_id = f.extended ? (f.id | CAN_EFF_FLAG) : f.id;
      // EFF and RTR bits in the mask: a filter for a standard id must not match extended ones.
      k.can_mask = (f.extended ? (f.mask & CAN_EFF_MASK) : (f.mask & CAN_SFF_MASK)) | CAN_EFF_FLAG;
      filters.push_back(k);
    }
    if (::setsockopt(fd.get(), SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                     static_cast<socklen_t>(filters.size() * sizeof(can_filter))) != 0) {
      throw Error(where + ": CAN_RAW_FILTER failed: " + std::strerror(errno));
    }
  }
  const can_err_mask_t err_mask = CAN_ERR_TX_TIMEOUT | CAN_ERR_CRTL | CAN_ERR_BUSOFF |
                                  CAN_ERR_RESTARTED | CAN_ERR_BUSERROR | CAN_ERR_ACK;
  if (::setsockopt(fd.get(), SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0) {
    throw Error(where + ": CAN_RAW_ERR_FILTER failed: " + std::strerror(errno));
  }
  const int own = options.receive_own_frames ? 1 : 0;
  ::setsockopt(fd.get(), SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof own);
  const int on = 1;
  ::setsockopt(fd.get(), SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on);
  ::setsockopt(fd.get(), SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on);

  const unsigned index = ::if_nametoindex(options.interface.c_str());
  if (index == 0) {
    throw Error(where + ": no such network interface (" + std::strerror(errno) +
                "); check `ip link show " + options.interface + "`");
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (::bind(fd.get(), reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    throw Error(where + ": bind failed: " + std::strerror(errno));
  }
  return std::make_unique<SocketCanBus>(std::move(fd), options.interface);
}

}  // namespace nav::can
