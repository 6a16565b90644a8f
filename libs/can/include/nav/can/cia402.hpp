#pragma once
// CANopen CiA 402 drives in profile velocity mode: NMT, expedited SDO writes that set up the
// PDOs, the controlword/statusword power state machine, 0x60FF target velocity out, 0x6064
// position and 0x606C velocity actual back, heartbeat consumer, EMCY faults.
//
// PDO layout configured at enable (node n):
//   RPDO1 0x200+n: controlword 0x6040 (u16), target velocity 0x60FF (i32)
//   TPDO1 0x180+n: statusword 0x6041 (u16)                         event timer = pdo period
//   TPDO2 0x280+n: position actual 0x6064 (i32), velocity actual 0x606C (i32)  same timer

#include <array>
#include <cstdint>

#include "nav/can/drive_config.hpp"
#include "nav/can/wheel_drives.hpp"

namespace nav::can::cia402 {

enum class NmtCommand : std::uint8_t {
  start = 0x01,
  stop = 0x02,
  enter_pre_operational = 0x80,
  reset_node = 0x81,
  reset_communication = 0x82,
};

/// Heartbeat (0x700+n) states.
enum class NmtState : std::uint8_t {
  boot_up = 0x00,
  stopped = 0x04,
  operational = 0x05,
  pre_operational = 0x7F,
};

/// CiA 402 power states, decoded from the statusword.
enum class PowerState : int {
  unknown = 0,
  not_ready_to_switch_on = 1,
  switch_on_disabled = 2,
  ready_to_switch_on = 3,
  switched_on = 4,
  operation_enabled = 5,
  quick_stop_active = 6,
  fault_reaction_active = 7,
  fault = 8,
};
const char* to_string(PowerState state);

PowerState decode_statusword(std::uint16_t statusword);

namespace controlword {
constexpr std::uint16_t disable_voltage = 0x0000;
constexpr std::uint16_t shutdown = 0x0006;
constexpr std::uint16_t switch_on = 0x0007;
constexpr std::uint16_t enable_operation = 0x000F;
constexpr std::uint16_t quick_stop = 0x0002;
constexpr std::uint16_t fault_reset = 0x0080;
}  // namespace controlword

/// The controlword that moves a drive in `state` one step toward operation enabled.
std::uint16_t next_controlword(PowerState state);

constexpr std::uint32_t kSdoRequestBase = 0x600;
constexpr std::uint32_t kSdoResponseBase = 0x580;
constexpr std::uint32_t kRpdo1Base = 0x200;
constexpr std::uint32_t kTpdo1Base = 0x180;
constexpr std::uint32_t kTpdo2Base = 0x280;
constexpr std::uint32_t kHeartbeatBase = 0x700;
constexpr std::uint32_t kEmcyBase = 0x080;
constexpr std::int8_t kProfileVelocityMode = 3;

CanFrame nmt(NmtCommand command, int node);
/// Expedited download (write) of `size` (1, 2 or 4) bytes.
CanFrame sdo_download(int node, std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                      int size);
CanFrame rpdo1(int node, std::uint16_t controlword, std::int32_t target_velocity);
CanFrame heartbeat(int node, NmtState state);

enum class SdoReplyKind : int { download_ok = 0, abort = 1, other = 2 };
struct SdoReply {
  SdoReplyKind kind = SdoReplyKind::other;
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint32_t abort_code = 0;
};
/// Decodes a server→client SDO frame (0x580+n); false if it is not one of `node`.
bool decode_sdo_reply(const CanFrame& frame, int node, SdoReply& out);

/// One expedited write of the set-up sequence.
struct SdoWrite {
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint32_t value = 0;
  int size = 4;
};
constexpr std::size_t kSetupWrites = 24;
/// The set-up writes for one node (heartbeat producer, mode of operation, PDO mapping).
std::array<SdoWrite, kSetupWrites> setup_writes(int node, const Cia402Config& config);

class Cia402Drives final : public BusWheelDrives {
 public:
  /// Throws nav::Error for node ids outside 1..127 or equal nodes.
  Cia402Drives(Bus& bus, const DriveConfig& config);

  SendStatus send_velocity(double left_mm_s, double right_mm_s) noexcept override;
  EnableStatus enable(MonoTime now) noexcept override;
  SendStatus idle() noexcept override;
  bool is_host_frame(const CanFrame& frame) const noexcept override;
  SendStatus clear_errors() noexcept override;

  PowerState power_state(Wheel w) const { return nodes_[index(w)].power; }
  /// The SDO abort code that failed enabling (0 if none).
  std::uint32_t abort_code(Wheel w) const { return nodes_[index(w)].abort_code; }

 private:
  enum class Phase : int { pre_operational, configuring, starting, power, enabled, failed };
  struct Node {
    int id = 0;
    Phase phase = Phase::pre_operational;
    std::array<SdoWrite, kSetupWrites> writes{};
    std::size_t next_write = 0;
    bool awaiting = false;
    int attempts = 0;
    MonoTime sent_time{};
    std::uint32_t abort_code = 0;
    PowerState power = PowerState::unknown;
    std::uint16_t controlword = controlword::disable_voltage;
    WheelScale scale{};
  };

  void handle_frame(const CanFrame& frame) noexcept override;
  EnableStatus step(Node& node, WheelFeedback& w, MonoTime now) noexcept;
  void send_write(Node& node, MonoTime now) noexcept;

  DriveConfig config_;
  std::array<Node, 2> nodes_{};
};

}  // namespace nav::can::cia402
