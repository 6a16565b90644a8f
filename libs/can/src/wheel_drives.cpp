#include "nav/can/wheel_drives.hpp"

#include "nav/can/bus_health.hpp"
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
  // Drain everything pending: a full batch (or one the backend cut short to keep room for
  // events) means more may be queued. Bounded, so a flood cannot hold the cycle: 64 rounds are
  // 4096 frames, some 25 times what a 1 Mbit/s bus carries in a 20 ms cycle.
  Duration wait = timeout;
  int rounds = 0;
  do {
    bus_.poll(wait, batch_);
    wait = Duration::zero();
    fold_bus_events(feedback_.bus, batch_);
    for (std::size_t i = 0; i < batch_.frame_count; ++i) handle_frame(batch_.frames[i]);
  } while ((batch_.full() || batch_.more) && ++rounds < 64);
}

}  // namespace nav::can
