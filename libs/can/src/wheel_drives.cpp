#include "nav/can/wheel_drives.hpp"

#include "nav/can/cia402.hpp"
#include "nav/can/drive_config.hpp"
#include "nav/can/mapped.hpp"
#include "nav/can/odrive.hpp"

namespace nav::can {

std::unique_ptr<BusWheelDrives> make_wheel_drives(Bus& bus, const DriveConfig& config) {
  switch (config.protocol) {
    case DriveProtocolKind::odrive:
      return std::make_unique<odrive::OdriveDrives>(bus, config);
    case DriveProtocolKind::cia402:
      return std::make_unique<cia402::Cia402Drives>(bus, config);
    case DriveProtocolKind::mapped:
      return std::make_unique<mapped::MappedDrives>(bus, config);
  }
  return nullptr;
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
