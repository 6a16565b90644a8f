#include "nav/can/sim_drive_side.hpp"

#include <array>
#include <climits>
#include <cmath>

#include "nav/can/mapped.hpp"
#include "nav/can/odrive.hpp"
#include "nav/can/odrive_sim.hpp"

namespace nav::can {
namespace {

class OdriveSim final : public SimulatedDriveSide {
 public:
  OdriveSim(const can::DriveConfig& c, double watchdog_s)
      : axes_{can::odrive::SimulatedAxis({c.drives[0].node, c.odrive.heartbeat_period_s,
                                          c.odrive.encoder_period_s, watchdog_s}),
              can::odrive::SimulatedAxis({c.drives[1].node, c.odrive.heartbeat_period_s,
                                          c.odrive.encoder_period_s, watchdog_s})},
        scale_{c.scale(can::Wheel::left), c.scale(can::Wheel::right)},
        node_{c.drives[0].node, c.drives[1].node} {}
  unsigned handle(const can::CanFrame& f, MonoTime now, can::Bus& bus) override {
    unsigned mask = 0;
    for (std::size_t i = 0; i < 2; ++i) {
      if (axes_[i].handle(f, now, bus) && !f.rtr &&
          f.id == can::odrive::arbitration_id(node_[i], can::odrive::Command::set_input_vel))
        mask |= 1U << i;
    }
    return mask;
  }
  void update(MonoTime now, can::Bus& bus) override {
    for (auto& a : axes_) a.update(now, bus);
  }
  double setpoint_mm_s(std::size_t i) const override {
    return scale_[i].to_wheel_mm_s(axes_[i].velocity_setpoint_rev_s());
  }
  void set_measured(std::size_t i, double travel_mm, double speed_mm_s) override {
    axes_[i].set_measured(travel_mm / scale_[i].mm_per_motor_rev,
                          speed_mm_s / scale_[i].mm_per_motor_rev);
  }
  const char* state(std::size_t i) const override {
    const auto& a = axes_[i];
    if (a.state() == can::odrive::AxisState::closed_loop_control) return "closed-loop";
    if ((a.axis_error() & can::odrive::kErrorWatchdogTimerExpired) != 0) return "watchdog";
    if (a.axis_error() != 0) return "error";
    return "idle";
  }
  std::uint32_t node(std::size_t i) const override { return static_cast<std::uint32_t>(node_[i]); }

 private:
  std::array<can::odrive::SimulatedAxis, 2> axes_;
  std::array<can::WheelScale, 2> scale_;
  std::array<int, 2> node_;
};

class Cia402Sim final : public SimulatedDriveSide {
 public:
  Cia402Sim(const can::DriveConfig& c, double watchdog_s, can::cia402::WatchdogReaction reaction)
      : drives_{can::cia402::SimulatedDrive({c.drives[0].node, watchdog_s, reaction}),
                can::cia402::SimulatedDrive({c.drives[1].node, watchdog_s, reaction})},
        scale_{c.scale(can::Wheel::left), c.scale(can::Wheel::right)},
        units_(c.cia402),
        node_{c.drives[0].node, c.drives[1].node} {}
  unsigned handle(const can::CanFrame& f, MonoTime now, can::Bus& bus) override {
    unsigned mask = 0;
    for (std::size_t i = 0; i < 2; ++i) {
      std::uint16_t cw = 0;
      std::int32_t v = 0;
      if (drives_[i].handle(f, now, bus) && can::cia402::decode_rpdo1(f, node_[i], cw, v))
        mask |= 1U << i;
    }
    return mask;
  }
  void update(MonoTime now, can::Bus& bus) override {
    for (auto& d : drives_) d.update(now, bus);
  }
  double setpoint_mm_s(std::size_t i) const override {
    return scale_[i].to_wheel_mm_s(static_cast<double>(drives_[i].velocity_setpoint()) /
                                   units_.velocity_units_per_rev_s);
  }
  void set_measured(std::size_t i, double travel_mm, double speed_mm_s) override {
    const double rev = travel_mm / scale_[i].mm_per_motor_rev;
    const double rev_s = speed_mm_s / scale_[i].mm_per_motor_rev;
    drives_[i].set_measured(to_i32(rev * units_.position_units_per_rev),
                            to_i32(rev_s * units_.velocity_units_per_rev_s));
  }
  const char* state(std::size_t i) const override {
    const can::cia402::PowerState p = drives_[i].power_state();
    if (drives_[i].watchdog_tripped() && p != can::cia402::PowerState::operation_enabled)
      return "watchdog";
    return can::cia402::to_string(p);
  }
  std::uint32_t node(std::size_t i) const override { return static_cast<std::uint32_t>(node_[i]); }

 private:
  static std::int32_t to_i32(double v) {
    const double r = std::round(v);
    if (!(r > -2147483648.0)) return INT32_MIN;
    if (!(r < 2147483647.0)) return INT32_MAX;
    return static_cast<std::int32_t>(r);
  }
  std::array<can::cia402::SimulatedDrive, 2> drives_;
  std::array<can::WheelScale, 2> scale_;
  can::Cia402Config units_;
  std::array<int, 2> node_;
};

class MappedSim final : public SimulatedDriveSide {
 public:
  MappedSim(const can::DriveConfig& c, double watchdog_s)
      : drives_(c, watchdog_s),
        node_{c.mapped.wheels[0].setpoint.id, c.mapped.wheels[1].setpoint.id} {}
  unsigned handle(const can::CanFrame& f, MonoTime now, can::Bus&) override {
    return drives_.handle(f, now);
  }
  void update(MonoTime now, can::Bus& bus) override { drives_.update(now, bus); }
  double setpoint_mm_s(std::size_t i) const override {
    return drives_.setpoint_mm_s(static_cast<can::Wheel>(i));
  }
  void set_measured(std::size_t i, double travel_mm, double speed_mm_s) override {
    drives_.set_measured(static_cast<can::Wheel>(i), travel_mm, speed_mm_s);
  }
  const char* state(std::size_t i) const override {
    const auto w = static_cast<can::Wheel>(i);
    if (drives_.commanded(w)) return "commanded";
    return drives_.watchdog_tripped(w) ? "watchdog" : "waiting";
  }
  std::uint32_t node(std::size_t i) const override { return node_[i]; }

 private:
  can::mapped::SimulatedDrives drives_;
  std::array<std::uint32_t, 2> node_;
};

}  // namespace

std::unique_ptr<SimulatedDriveSide> make_sim_drive_side(const DriveConfig& config,
                                                        double watchdog_s,
                                                        cia402::WatchdogReaction cia402_reaction) {
  switch (config.protocol) {
    case DriveProtocolKind::odrive:
      return std::make_unique<OdriveSim>(config, watchdog_s);
    case DriveProtocolKind::cia402:
      return std::make_unique<Cia402Sim>(config, watchdog_s, cia402_reaction);
    case DriveProtocolKind::mapped:
      return std::make_unique<MappedSim>(config, watchdog_s);
  }
  return nullptr;
}

}  // namespace nav::can
