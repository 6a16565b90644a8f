// Drive-protocol frames from the bus: the ODrive CAN Simple, CiA 402 and mapped decoders, and
// the three WheelDrives state machines fed with arbitrary traffic.
// Input: 1 byte protocol (odrive, cia402, mapped), then 15-byte records: can_id (4, little-
// endian; bit 31 extended, bit 30 remote request), dlc (1), data (8), action (1), dt (1, ms).
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "nav/can/cia402.hpp"
#include "nav/can/drive_config.hpp"
#include "nav/can/mapped.hpp"
#include "nav/can/odrive.hpp"
#include "nav/can/wheel_drives.hpp"
#include "nav/drive/drive_session.hpp"
#include "nav/yamlio/reader.hpp"

namespace {

using namespace nav::can;
using namespace nav::drive;

// Received frames come from the input; sent frames are checked and dropped.
class FuzzBus final : public Bus {
 public:
  std::vector<CanFrame> pending;
  SendStatus try_send(const CanFrame& frame) noexcept override {
    if (!is_valid(frame)) std::abort();  // the protocols only ever send valid frames
    return SendStatus::ok;
  }
  void poll(Duration, RxBatch& out) noexcept override {
    out.clear();
    std::size_t taken = 0;
    while (taken < pending.size() && out.push_frame(pending[taken])) ++taken;
    pending.erase(pending.begin(), pending.begin() + static_cast<std::ptrdiff_t>(taken));
  }
  int fd() const noexcept override { return -1; }
  const std::string& name() const noexcept override { return name_; }

 private:
  std::string name_ = "fuzz0";
};

constexpr const char* kMappedYaml = R"(format: tablenav-drives/1
protocol: mapped
wheel: {diameter_mm: 80, gear_ratio: 1}
left: {sign: -1}
mapped:
  left:
    setpoint: {id: 0x300, dlc: 4, offset_bits: 0, bits: 16, type: signed, scale: 0.5}
    velocity: {id: 0x310, offset_bits: 0, bits: 16, type: signed, scale: 0.5, period_s: 0.01}
    position: {id: 0x310, offset_bits: 16, bits: 32, type: signed, endian: big, scale: 0.1}
    fault: {id: 0x310, offset_bits: 48, bits: 8, type: unsigned}
  right:
    setpoint: {id: 0x300, dlc: 4, offset_bits: 16, bits: 16, type: signed, scale: 0.5}
    velocity: {id: 0x311, offset_bits: 0, bits: 32, type: float32, period_s: 0.02,
               stale_after_s: 0.05}
    heartbeat: {id: 0x18FF0001, extended: true, period_s: 0.1}
)";

const DriveConfig& config(int which) {
  static const DriveConfig configs[3] = {
      load_drive_config_file(FUZZ_SOURCE_DIR "/config/drives-odrive.yaml"),
      load_drive_config_file(FUZZ_SOURCE_DIR "/config/drives-cia402.yaml"),
      load_drive_config_string(kMappedYaml, "mapped.yaml"),
  };
  return configs[which];
}

CanFrame frame_of(const std::uint8_t* r, MonoTime t) {
  const std::uint32_t word = r[0] | (r[1] << 8) | (r[2] << 16) | (std::uint32_t{r[3]} << 24);
  CanFrame f;
  f.extended = (word & 0x80000000u) != 0;
  f.rtr = (word & 0x40000000u) != 0;
  f.id = word & (f.extended ? kExtendedIdMask : kStandardIdMask);
  f.dlc = static_cast<std::uint8_t>(r[4] % 9);
  for (std::size_t i = 0; i < kMaxDlc; ++i) f.data[i] = r[5 + i];
  f.time = t;
  return f;
}

// A signal spec within what the drive-config loader accepts, from the frame's own bytes.
SignalSpec spec_of(const CanFrame& f, std::uint8_t knob) {
  SignalSpec s;
  s.present = true;
  s.id = f.id;
  s.extended = f.extended;
  s.type = static_cast<SignalType>(knob % 3);
  s.big_endian = (knob & 4) != 0;
  s.bits = s.type == SignalType::float32 ? 32 : 1 + (f.data[0] % 32);
  s.offset_bits = f.data[1] % 64;
  if (s.big_endian || s.type == SignalType::float32) {
    s.bits = std::max(8, s.bits / 8 * 8);
    s.offset_bits = s.offset_bits / 8 * 8;
  }
  if (s.offset_bits + s.bits > 64) s.offset_bits = (64 - s.bits) / 8 * 8;  // the loader's check
  s.dlc = 8;
  s.scale = 0.5;
  return s;
}

void check_finite(const WheelFeedback& w) {
  // Decoded odometry must never be NaN/inf: the controller would integrate it.
  if (w.has_odometry && (!std::isfinite(w.position_mm) || !std::isfinite(w.velocity_mm_s)))
    std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const int which = data[0] % 3;
  FuzzBus bus;
  std::unique_ptr<BusWheelDrives> drives = make_wheel_drives(bus, config(which));
  MonoTime now{};
  for (std::size_t at = 1; at + 15 <= size; at += 15) {
    const std::uint8_t* r = data + at;
    const std::uint8_t action = r[13];
    now += std::chrono::milliseconds(r[14]);
    const CanFrame f = frame_of(r, now);

    // The stateless decoders, on every frame.
    odrive::Heartbeat hb;
    (void)odrive::decode_heartbeat(f, hb);
    odrive::EncoderEstimates ee;
    (void)odrive::decode_encoder_estimates(f, ee);
    float vel = 0, torque = 0;
    (void)odrive::decode_set_input_vel(f, vel, torque);
    odrive::AxisState state{};
    (void)odrive::decode_set_axis_state(f, state);
    odrive::ControlMode control{};
    odrive::InputMode input{};
    (void)odrive::decode_set_controller_mode(f, control, input);
    (void)cia402::decode_statusword(static_cast<std::uint16_t>(f.data[0] | (f.data[1] << 8)));
    cia402::SdoReply reply;
    (void)cia402::decode_sdo_reply(f, 1 + action % 127, reply);
    const SignalSpec spec = spec_of(f, action);
    double value = 0;
    if (mapped::decode(f, spec, value) && !std::isfinite(value)) std::abort();
    CanFrame copy = f;
    mapped::encode(copy, spec, value);

    // The drives' state machines.
    bus.pending.push_back(f);
    drives->poll(Duration{0});
    for (const WheelFeedback& w : drives->feedback().wheels) check_finite(w);
    switch (action >> 5) {
      case 0:
        (void)drives->enable(now);
        break;
      case 1:
        (void)drives->send_velocity(static_cast<std::int8_t>(r[5]) * 10.0,
                                    static_cast<std::int8_t>(r[6]) * 10.0);
        break;
      case 2:
        (void)drives->idle();
        break;
      case 3:
        (void)drives->clear_errors();
        break;
      default:
        break;
    }
  }
  return 0;
}
