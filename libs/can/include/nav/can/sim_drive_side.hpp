#pragma once
// The drives' end of a CAN bus for nav-sim, tests and bench work: the two simulated wheel
// drives of a drive configuration (ODrive CAN Simple axes, CiA 402 drives or mapped signals),
// behind one interface. CAN frames in, each wheel's setpoint out (mm/s, + forward); each
// wheel's travel and speed in, from whatever moves the wheels (nav::sim's robot model).

#include <cstdint>
#include <memory>

#include "nav/can/cia402_sim.hpp"
#include "nav/can/drive_config.hpp"

namespace nav::can {

class SimulatedDriveSide {
 public:
  virtual ~SimulatedDriveSide() = default;
  /// Applies a frame; returns the wheels (bit mask, 1 left, 2 right) it was a setpoint for
  /// (what the watchdogs wait for).
  virtual unsigned handle(const CanFrame& f, MonoTime now, Bus& bus) = 0;
  virtual void update(MonoTime now, Bus& bus) = 0;
  virtual double setpoint_mm_s(std::size_t wheel) const = 0;
  virtual void set_measured(std::size_t wheel, double travel_mm, double speed_mm_s) = 0;
  /// The state as one word for the log and the messages; "watchdog" once the command
  /// watchdog disarmed the wheel.
  virtual const char* state(std::size_t wheel) const = 0;
  /// Node id, or the setpoint's CAN id for mapped drives.
  virtual std::uint32_t node(std::size_t wheel) const = 0;
};

/// The two drives of `config` (its protocol, nodes, scales and units), disarming after
/// `watchdog_s` without a setpoint (0: never); CiA 402 drives then react with `cia402_reaction`.
std::unique_ptr<SimulatedDriveSide> make_sim_drive_side(
    const DriveConfig& config, double watchdog_s,
    cia402::WatchdogReaction cia402_reaction = cia402::WatchdogReaction::quick_stop);

}  // namespace nav::can
