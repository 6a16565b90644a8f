#pragma once
// The drive side of CiA 402 profile velocity, for simulated drives (nav-sim, tests): NMT,
// expedited SDO downloads into a small object dictionary (the objects Cia402Drives writes),
// boot-up and heartbeat, the power state machine driven by the RPDO1 controlword, TPDO1/TPDO2
// on their event timers, and an RPDO watchdog (no RPDO for watchdog_s while operation is
// enabled → fault, EMCY 0x8250). Motor physics is the caller's, in drive units.

#include <array>
#include <cstdint>

#include "nav/can/bus.hpp"
#include "nav/can/cia402.hpp"

namespace nav::can::cia402 {

constexpr std::uint16_t kEmcyRpdoTimeout = 0x8250;

struct SimulatedDriveOptions {
  int node = 1;
  double watchdog_s = 0.1;  ///< 0 disables it
};

class SimulatedDrive {
 public:
  explicit SimulatedDrive(const SimulatedDriveOptions& options) : options_(options) {}

  /// Applies one received frame; true if it was for this drive.
  bool handle(const CanFrame& frame, MonoTime now, Bus& bus) noexcept;
  /// Boot-up, heartbeat, TPDOs when due, the watchdog. Call every simulation step.
  void update(MonoTime now, Bus& bus) noexcept;

  /// Target velocity (0x60FF units) while operation is enabled, else 0.
  std::int32_t velocity_setpoint() const noexcept {
    return decode_statusword(statusword_) == PowerState::operation_enabled ? target_velocity_ : 0;
  }
  void set_measured(std::int32_t position, std::int32_t velocity) noexcept {
    position_ = position;
    velocity_ = velocity;
  }
  /// Drive fault (e.g. overcurrent): fault state plus an EMCY with `code`.
  void raise_fault(std::uint16_t code, Bus& bus) noexcept;

  PowerState power_state() const noexcept { return decode_statusword(statusword_); }
  bool operational() const noexcept { return nmt_ == NmtState::operational; }
  std::int8_t mode_of_operation() const noexcept { return mode_; }
  bool silent = false;  ///< stop transmitting

 private:
  void apply_controlword(std::uint16_t cw) noexcept;
  bool write_object(std::uint16_t index, std::uint8_t sub, std::uint32_t value) noexcept;

  SimulatedDriveOptions options_;
  NmtState nmt_ = NmtState::boot_up;
  bool booted_ = false;
  std::uint16_t statusword_ = 0x0250;  // switch on disabled
  std::int32_t target_velocity_ = 0;
  std::int32_t position_ = 0;
  std::int32_t velocity_ = 0;
  std::int8_t mode_ = 0;
  std::uint16_t heartbeat_ms_ = 0;
  std::array<std::uint32_t, 2> tpdo_cob_{0x80000000U, 0x80000000U};
  std::array<std::uint16_t, 2> tpdo_timer_ms_{0, 0};
  std::uint32_t rpdo_cob_ = 0x80000000U;
  MonoTime last_rpdo_{};
  MonoTime next_heartbeat_{};
  std::array<MonoTime, 2> next_tpdo_{};
};

}  // namespace nav::can::cia402
