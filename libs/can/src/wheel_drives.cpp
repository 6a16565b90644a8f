#include "nav/can/wheel_drives.hpp"

namespace nav::can {

const char* to_string(AxisStatus status) {
  switch (status) {
    case AxisStatus::unknown:
      return "unknown";
    case AxisStatus::idle:
      return "idle";
    case AxisStatus::enabling:
      return "enabling";
    case AxisStatus::enabled:
      return "enabled";
    case AxisStatus::fault:
      return "fault";
  }
  return "?";
}

const char* to_string(EnableStatus status) {
  switch (status) {
    case EnableStatus::in_progress:
      return "in_progress";
    case EnableStatus::enabled:
      return "enabled";
    case EnableStatus::failed:
      return "failed";
  }
  return "?";
}

SendStatus BusWheelDrives::send(const CanFrame& frame) noexcept {
  const SendStatus s = bus_.try_send(frame);
  if (s == SendStatus::bus_off) feedback_.bus.bus_off = true;
  if (s == SendStatus::io_error) feedback_.bus.device_lost = true;
  return s;
}

void BusWheelDrives::poll(Duration timeout) noexcept {
  // Drain everything pending: a full batch means more may be queued.
  Duration wait = timeout;
  do {
    bus_.poll(wait, batch_);
    wait = Duration::zero();
    BusHealth& h = feedback_.bus;
    for (std::size_t i = 0; i < batch_.event_count; ++i) {
      const BusEvent& e = batch_.events[i];
      h.last_event_time = e.time;
      switch (e.kind) {
        case BusEventKind::error_frame:
          ++h.error_frames;
          break;
        case BusEventKind::bus_off:
          h.bus_off = true;
          break;
        case BusEventKind::restarted:
          h.bus_off = false;
          break;
        case BusEventKind::error_passive:
          ++h.error_passive_events;
          break;
        case BusEventKind::rx_overflow:
          ++h.rx_overflows;
          break;
        case BusEventKind::malformed_input:
          ++h.malformed_inputs;
          break;
        case BusEventKind::device_lost:
          h.device_lost = true;
          break;
        case BusEventKind::error_warning:
        case BusEventKind::adapter_status:
        case BusEventKind::adapter_error:
        case BusEventKind::end_of_log:
          break;
      }
    }
    for (std::size_t i = 0; i < batch_.frame_count; ++i) handle_frame(batch_.frames[i]);
  } while (batch_.full());
}

}  // namespace nav::can
