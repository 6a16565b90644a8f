#include "nav/drive/drive_session.hpp"

namespace nav::drive {

const SupervisorDecision& DriveSession::decide(MonoTime now) noexcept {
  now_ = now;
  decision_ = supervisor_.step({now, &drives_.feedback(), last_send_, last_enable_});
  return decision_;
}

CycleReport DriveSession::apply(double left_mm_s, double right_mm_s) noexcept {
  CycleReport r;
  r.decision = decision_;
  switch (decision_.action) {
    case DriveAction::send_zero:
      r.send = drives_.send_velocity(0.0, 0.0);
      break;
    case DriveAction::send_zero_and_enable:
      r.send = drives_.send_velocity(0.0, 0.0);
      last_enable_ = drives_.enable(now_);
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

}  // namespace nav::drive
