#pragma once
// CANopen CiA 402 drives in profile velocity mode: NMT, SDO reads of the identity (segmented
// where long), expedited SDO writes that set up the heartbeat consumer, 0x6007 and the PDOs, the
// controlword/statusword power state machine, 0x60FF target velocity out, 0x6064 position and
// 0x606C velocity actual back, heartbeat consumer, EMCY faults.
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

/// The canonical statusword of a power state (remote bit 9 and voltage-enabled bit 4 set, as
/// drives report them); decode_statusword(statusword_of(s)) == s for every state but unknown.
std::uint16_t statusword_of(PowerState state);

/// The PDO mapping entries (index << 16 | sub << 8 | bits) Cia402Drives writes, in order; the
/// simulated drive accepts exactly these.
constexpr std::array<std::uint32_t, 2> kRpdo1Mapping{0x60400010, 0x60FF0020};
constexpr std::array<std::uint32_t, 1> kTpdo1Mapping{0x60410010};
constexpr std::array<std::uint32_t, 2> kTpdo2Mapping{0x60640020, 0x606C0020};

/// SDO abort codes (CiA 301) the simulated drive answers with.
namespace abort_code {
constexpr std::uint32_t bad_command = 0x05040001;  ///< command specifier unknown
constexpr std::uint32_t unsupported_access = 0x06010000;
constexpr std::uint32_t read_only = 0x06010002;        ///< write to a read-only object
constexpr std::uint32_t no_object = 0x06020000;        ///< object not in the dictionary
constexpr std::uint32_t cannot_map = 0x06040041;       ///< object cannot be mapped to the PDO
constexpr std::uint32_t length_mismatch = 0x06070010;  ///< data type / length does not match
constexpr std::uint32_t no_sub_index = 0x06090011;
constexpr std::uint32_t value_range = 0x06090030;
constexpr std::uint32_t toggle_bit = 0x05030000;    ///< toggle bit not alternated
constexpr std::uint32_t sdo_timeout = 0x05040000;   ///< SDO protocol timed out
constexpr std::uint32_t too_long = 0x06070012;      ///< data type length too high
constexpr std::uint32_t write_only = 0x06010001;    ///< read of a write-only object
constexpr std::uint32_t device_state = 0x08000022;  ///< not in the present device state
}  // namespace abort_code

// Host → drive.
CanFrame nmt(NmtCommand command, int node);
/// Expedited download (write) of `size` (1, 2 or 4) bytes.
CanFrame sdo_download(int node, std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                      int size);
/// Upload (read) request.
CanFrame sdo_upload(int node, std::uint16_t index, std::uint8_t sub);
CanFrame rpdo1(int node, std::uint16_t controlword, std::int32_t target_velocity);

// Drive → host.
CanFrame heartbeat(int node, NmtState state);
CanFrame sdo_download_reply(int node, std::uint16_t index, std::uint8_t sub);
/// Expedited upload reply with `size` (1, 2 or 4) bytes.
CanFrame sdo_upload_reply(int node, std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                          int size);
CanFrame sdo_abort(int node, std::uint16_t index, std::uint8_t sub, std::uint32_t code);

// Segmented SDO transfers (CiA 301), for values longer than 4 bytes (strings: 0x1008 device
// name): an initiate with the size, then segments of up to 7 bytes with a toggle bit that
// alternates from 0, the last one flagged.
/// Host → drive: initiate a segmented download of `size` bytes (command 0x21).
CanFrame sdo_download_segmented(int node, std::uint16_t index, std::uint8_t sub,
                                std::uint32_t size);
/// Host → drive: one download segment (`n` <= 7 bytes).
CanFrame sdo_download_segment(int node, bool toggle, const std::uint8_t* data, std::size_t n,
                              bool last);
/// Host → drive: request the next upload segment.
CanFrame sdo_upload_segment_request(int node, bool toggle);
/// Drive → host: the upload will come in segments, `size` bytes in all (command 0x41).
CanFrame sdo_upload_segmented_reply(int node, std::uint16_t index, std::uint8_t sub,
                                    std::uint32_t size);
/// Drive → host: one upload segment.
CanFrame sdo_upload_segment(int node, bool toggle, const std::uint8_t* data, std::size_t n,
                            bool last);
/// Drive → host: download segment received.
CanFrame sdo_download_segment_reply(int node, bool toggle);
/// Host → drive abort (e.g. on a toggle error) looks like the drive's: command 0x80.
CanFrame sdo_client_abort(int node, std::uint16_t index, std::uint8_t sub, std::uint32_t code);

CanFrame tpdo1(int node, std::uint16_t statusword);
CanFrame tpdo2(int node, std::int32_t position, std::int32_t velocity);
/// Emergency: error code, error register (0x1001), no vendor bytes.
CanFrame emcy(int node, std::uint16_t error_code, std::uint8_t error_register);

enum class SdoReplyKind : int {
  download_ok = 0,
  abort = 1,
  other = 2,
  upload_ok = 3,
  upload_segmented = 4,     ///< initiate reply of a segmented upload: `value` is the size
  upload_segment = 5,       ///< `segment`, `segment_length`, `toggle`, `last`
  download_segment_ok = 6,  ///< `toggle`
};
struct SdoReply {
  SdoReplyKind kind = SdoReplyKind::other;
  std::uint16_t index = 0;  ///< not in segment frames (0)
  std::uint8_t sub = 0;
  std::uint32_t abort_code = 0;
  std::uint32_t value = 0;  ///< upload_ok: the value (size bytes, little-endian)
  int size = 0;             ///< upload_ok: 1..4, 0 when the reply does not say
  std::array<std::uint8_t, 7> segment{};
  std::size_t segment_length = 0;
  bool toggle = false;
  bool last = false;
};
/// Decodes a server→client SDO frame (0x580+n); false if it is not one of `node`.
bool decode_sdo_reply(const CanFrame& frame, int node, SdoReply& out);

// Drive side decoding of host frames. False for another node, another object or a short frame.
/// NMT; `target` is the addressed node (0: all nodes).
bool decode_nmt(const CanFrame& frame, NmtCommand& command, int& target);
enum class SdoRequestKind : int {
  download = 0,
  upload = 1,
  other = 2,
  download_segment = 3,  ///< `segment`, `segment_length`, `toggle`, `last`
  upload_segment = 4,    ///< `toggle`
  abort = 5,             ///< the client aborts the transfer
};
struct SdoRequest {
  SdoRequestKind kind = SdoRequestKind::other;
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint32_t value = 0;  ///< download: the expedited data, or the segmented size
  int size = 0;             ///< download: 1..4 bytes, 0 when not indicated (then 4 are read)
  bool expedited = false;   ///< download: false means a segmented transfer was asked for
  bool size_indicated = false;
  std::array<std::uint8_t, 7> segment{};
  std::size_t segment_length = 0;
  bool toggle = false;
  bool last = false;
};
/// A client→server SDO frame (0x600+n, 8 bytes).
bool decode_sdo_request(const CanFrame& frame, int node, SdoRequest& out);
bool decode_rpdo1(const CanFrame& frame, int node, std::uint16_t& controlword,
                  std::int32_t& target_velocity);

// Host side decoding of drive frames.
bool decode_heartbeat(const CanFrame& frame, int node, NmtState& state);
bool decode_tpdo1(const CanFrame& frame, int node, std::uint16_t& statusword);
bool decode_tpdo2(const CanFrame& frame, int node, std::int32_t& position, std::int32_t& velocity);
bool decode_emcy(const CanFrame& frame, int node, std::uint16_t& error_code);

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

/// One SDO transfer of the enable sequence: a read (upload, expedited or segmented) or an
/// expedited write. An optional read that is aborted is skipped (the object is not mandatory).
struct SdoStep {
  bool read = false;
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint32_t value = 0;  ///< write: the value
  int size = 4;             ///< write: 1, 2 or 4 bytes
  bool optional = false;
};
constexpr std::size_t kMaxSetupSteps = 6 + 2 + kSetupWrites;
/// The whole enable sequence of one node: identity reads (0x1000 device type, 0x1018:01..04
/// vendor, product, revision, serial, 0x1008 device name), the heartbeat consumer 0x1016:01
/// (the host's node and `heartbeat_consumer_s`, when that is not 0), 0x6007 (`on_host_loss`),
/// then setup_writes(). Returns the number of steps written to `out`.
std::size_t setup_steps(int node, const Cia402Config& config,
                        std::array<SdoStep, kMaxSetupSteps>& out);

/// The device type's profile (0x1000 bits 0..15) a CiA 402 drive reports.
constexpr std::uint32_t kDeviceProfile402 = 402;
/// Enable failure code (in abort_code()) when 0x1000 does not name a CiA 402 device (CiA 301
/// "general internal incompatibility in the device").
constexpr std::uint32_t kNotCia402Device = 0x06040047;

/// What the host read from a drive before enabling it.
struct DriveIdentity {
  std::uint32_t device_type = 0;  ///< 0x1000
  std::uint32_t vendor_id = 0;    ///< 0x1018:01..04 (0 when a drive does not have them)
  std::uint32_t product_code = 0;
  std::uint32_t revision = 0;
  std::uint32_t serial = 0;
  std::array<char, 33> name{};  ///< 0x1008, NUL-terminated (empty when absent), at most 32
};

class Cia402Drives final : public BusWheelDrives {
 public:
  /// Throws nav::Error for node ids outside 1..127, equal nodes or a drive node equal to the
  /// host's (heartbeat) node.
  Cia402Drives(Bus& bus, const DriveConfig& config);

  SendStatus send_velocity(double left_mm_s, double right_mm_s) noexcept override;
  EnableStatus enable(MonoTime now) noexcept override;
  SendStatus idle() noexcept override;
  bool is_host_frame(const CanFrame& frame) const noexcept override;
  SendStatus clear_errors() noexcept override;

  PowerState power_state(Wheel w) const { return nodes_[index(w)].power; }
  /// The SDO abort code that failed enabling (0 if none; kNotCia402Device for a wrong device
  /// type; abort_code::sdo_timeout when the drive never answered).
  std::uint32_t abort_code(Wheel w) const { return nodes_[index(w)].abort_code; }
  /// The identity read during the last enable.
  const DriveIdentity& identity(Wheel w) const { return nodes_[index(w)].identity; }

 private:
  enum class Phase : int { pre_operational, configuring, starting, power, enabled, failed };
  struct Node {
    int id = 0;
    Phase phase = Phase::pre_operational;
    std::array<SdoStep, kMaxSetupSteps> steps{};
    std::size_t step_count = 0;
    std::size_t next_write = 0;  // the next step
    bool awaiting = false;
    bool segmented = false;  // a segmented upload of the current step is running
    bool toggle = false;
    std::size_t received = 0;  // bytes of the segmented upload so far
    DriveIdentity identity{};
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
  void finish_step(Node& node, const SdoReply& reply, MonoTime now) noexcept;
  void handle_sdo_reply(Node& node, const SdoReply& reply, MonoTime time) noexcept;

  DriveConfig config_;
  bool host_heartbeat_ = false;
  std::array<Node, 2> nodes_{};
};

}  // namespace nav::can::cia402
