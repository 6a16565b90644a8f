#pragma once
// The drive side of CiA 402 profile velocity, for simulated drives (nav-sim, tests), built on
// the host's codecs (cia402.hpp) so both ends share one frame layout:
// - NMT: boot-up message, pre-operational → operational (start), stopped, resets;
// - an SDO server (expedited and segmented download and upload) over a small object
//   dictionary: the objects Cia402Drives writes plus the ones worth reading (0x1000, 0x1001,
//   0x1008/0x1009/0x100A strings, 0x1018 identity, 0x603F, 0x6041, 0x6061, 0x6064, 0x606C),
//   0x2000 a writable string of up to 32 bytes, abort codes for unknown objects or
//   sub-indices, read-only objects, wrong lengths, toggle errors and PDO mappings other than
//   the one layout of cia402.hpp;
// - a heartbeat consumer (0x1016:01): the host's heartbeat missing for the consumer time →
//   EMCY 0x8130 and the 0x6007 reaction;
// - the power state machine driven by the controlword (RPDO1 or an SDO write of 0x6040);
// - heartbeat producer (0x1017), TPDO1/TPDO2 on their event timers while operational;
// - an RPDO watchdog: no RPDO for watchdog_s while operation is enabled (or NMT leaving
//   operational) → EMCY 0x8250 and the reaction of 0x6007, abort connection option code
//   (quick stop by default: quick stop active until the host sends disable voltage; disable
//   voltage; fault).
// Motor physics is the caller's, in drive units.

#include <array>
#include <cstdint>

#include "nav/can/bus.hpp"
#include "nav/can/cia402.hpp"

namespace nav::can::cia402 {

constexpr std::uint16_t kEmcyRpdoTimeout = 0x8250;
constexpr std::uint16_t kEmcyHeartbeatLost = 0x8130;  ///< life guard / heartbeat error
/// 0x1018 identity of the simulated drive (serial number: 0x1000 + node).
constexpr std::uint32_t kVendorId = 0x4E415653;  ///< "NAVS", not a registered CiA vendor
constexpr std::uint32_t kProductCode = 0x00000402;
constexpr std::uint32_t kRevision = 0x00010000;
constexpr std::uint32_t kDeviceType = 0x00020192;  ///< 0x1000: CiA 402 drive, servo
/// 0x1001 error register bits (CiA 301).
constexpr std::uint8_t kErrorRegisterGeneric = 0x01;
constexpr std::uint8_t kErrorRegisterCommunication = 0x10;

/// 0x6007 abort connection option code: what the drive does when its host goes away.
enum class WatchdogReaction : std::int16_t {
  none = 0,
  fault = 1,            ///< fault (the host must reset it)
  disable_voltage = 2,  ///< switch on disabled
  quick_stop = 3,       ///< quick stop active (stop, then wait for disable voltage)
};

struct SimulatedDriveOptions {
  int node = 1;
  double watchdog_s = 0.1;  ///< 0 disables it
  WatchdogReaction reaction = WatchdogReaction::quick_stop;
};

class SimulatedDrive {
 public:
  explicit SimulatedDrive(const SimulatedDriveOptions& options)
      : options_(options), reaction_(options.reaction) {}

  /// Applies one received frame; true if it was for this drive.
  bool handle(const CanFrame& frame, MonoTime now, Bus& bus) noexcept;
  /// Boot-up, heartbeat, TPDOs when due, the watchdog. Call every simulation step.
  void update(MonoTime now, Bus& bus) noexcept;

  /// Target velocity (0x60FF units) while operation is enabled, else 0.
  std::int32_t velocity_setpoint() const noexcept {
    return power_ == PowerState::operation_enabled ? target_velocity_ : 0;
  }
  void set_measured(std::int32_t position, std::int32_t velocity) noexcept {
    position_ = position;
    velocity_ = velocity;
  }
  /// Drive fault (e.g. overcurrent): fault state plus an EMCY with `code`.
  void raise_fault(std::uint16_t code, Bus& bus) noexcept;

  PowerState power_state() const noexcept { return power_; }
  std::uint16_t statusword() const noexcept { return statusword_of(power_); }
  NmtState nmt_state() const noexcept { return nmt_; }
  bool operational() const noexcept { return nmt_ == NmtState::operational; }
  std::int8_t mode_of_operation() const noexcept { return mode_; }
  /// The watchdog (or an NMT change) took the drive out of operation enabled; cleared when it
  /// is enabled again.
  bool watchdog_tripped() const noexcept { return watchdog_tripped_; }
  /// Reception time of the last RPDO1 (the watchdog counts from it, or from entering
  /// operation enabled when that is later).
  MonoTime last_rpdo() const noexcept { return last_rpdo_; }
  MonoTime enabled_at() const noexcept { return enabled_at_; }
  /// 0x1001: generic (0x01) with any error, communication (0x10) after an RPDO timeout;
  /// cleared (and an EMCY 0x0000 sent) by a fault reset or by enabling again.
  std::uint8_t error_register() const noexcept { return error_register_; }
  bool silent = false;  ///< stop transmitting

 private:
  struct SdoTransfer {
    bool active = false;
    bool upload = false;
    std::uint16_t index = 0;
    std::uint8_t sub = 0;
    bool toggle = false;
    bool size_indicated = false;
    std::uint32_t expected = 0;
    std::array<std::uint8_t, 32> data{};
    std::size_t length = 0;
    std::size_t pos = 0;
  };

  void apply_controlword(std::uint16_t cw) noexcept;
  void clear_errors() noexcept;
  void lose_host(Bus& bus, std::uint16_t emcy_code) noexcept;
  void serve_sdo(const SdoRequest& request, Bus& bus) noexcept;
  bool string_object(std::uint16_t index, std::uint8_t sub, const char*& text, std::size_t& length,
                     bool& writable) const noexcept;
  std::uint32_t identity_value(std::uint8_t sub) const noexcept;
  int consumer_node() const noexcept { return static_cast<int>((consumer_ >> 16) & 0xFF); }
  void send(const CanFrame& f, Bus& bus) noexcept {
    if (!silent) bus.try_send(f);
  }
  std::uint32_t write_object(std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                             int size) noexcept;
  std::uint32_t read_object(std::uint16_t index, std::uint8_t sub, std::uint32_t& value,
                            int& size) const noexcept;
  void reset_communication() noexcept;

  // One PDO's communication and mapping parameters.
  struct Pdo {
    std::uint32_t cob_id = 0x80000000U;  // bit 31: not valid
    std::uint8_t transmission = 0xFF;
    std::uint16_t event_timer_ms = 0;
    std::uint8_t count = 0;
    std::array<std::uint32_t, 2> entries{};
  };

  SimulatedDriveOptions options_;
  NmtState nmt_ = NmtState::boot_up;
  bool booted_ = false;
  PowerState power_ = PowerState::switch_on_disabled;
  std::uint16_t controlword_ = 0;
  std::int32_t target_velocity_ = 0;
  std::int32_t position_ = 0;
  std::int32_t velocity_ = 0;
  std::int8_t mode_ = 0;
  WatchdogReaction reaction_;
  std::uint16_t error_code_ = 0;      // 0x603F
  std::uint8_t error_register_ = 0;   // 0x1001
  bool pending_error_reset_ = false;  // an EMCY 0x0000 to send at the next update
  MonoTime now_{};                    // of the frame or update being handled
  MonoTime enabled_at_{};
  SdoTransfer transfer_{};
  std::array<std::uint8_t, 32> label_{};  // 0x2000, a writable string (segmented transfers)
  std::size_t label_length_ = 0;
  std::uint32_t consumer_ = 0;  // 0x1016:01
  bool consumer_seen_ = false;
  bool consumer_tripped_ = false;
  MonoTime consumer_last_{};
  std::uint16_t heartbeat_ms_ = 0;
  Pdo rpdo_{};
  std::array<Pdo, 2> tpdo_{};
  bool watchdog_tripped_ = false;
  bool rpdo_timed_out_ = false;
  std::uint16_t sent_statusword_ = 0;  // the last TPDO1
  MonoTime last_rpdo_{};
  MonoTime next_heartbeat_{};
  std::array<MonoTime, 2> next_tpdo_{};
};

}  // namespace nav::can::cia402
