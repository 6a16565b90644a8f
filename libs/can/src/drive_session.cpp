#include "nav/can/drive_session.hpp"

#include "nav/can/cia402.hpp"
#include "nav/can/mapped.hpp"
#include "nav/can/odrive.hpp"

namespace nav::can {

std::unique_ptr<WheelDrives> make_wheel_drives(Bus& bus, const DriveConfig& config) {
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

CycleReport DriveSession::cycle(MonoTime now, double left_mm_s, double right_mm_s) noexcept {
  CycleReport r;
  r.decision = supervisor_.step({now, &drives_.feedback(), last_send_, last_enable_});
  switch (r.decision.action) {
    case DriveAction::send_zero:
      r.send = drives_.send_velocity(0.0, 0.0);
      break;
    case DriveAction::send_zero_and_enable:
      r.send = drives_.send_velocity(0.0, 0.0);
      last_enable_ = drives_.enable(now);
      break;
    case DriveAction::send_setpoints:
      r.send = drives_.send_velocity(left_mm_s, right_mm_s);
      r.sent_left_mm_s = left_mm_s;
      r.sent_right_mm_s = right_mm_s;
      break;
    case DriveAction::idle:
      r.send = drives_.idle();
      break;
    case DriveAction::nothing:
      break;
  }
  last_send_ = r.send;
  return r;
}

}  // namespace nav::can
