#pragma once
// A run against the built-in simulated robot in simulated time (what `nav-run --bus sim` does):
// the robot model of the bundle's robot with the flaws the parameters give (latency, encoder
// ticks, slip, start error), its WheelDrives face, a clock that advances the model one period
// per cycle, and supervisor limits in cycles of the map's period. Shared by nav-run, the
// scenario suite and the soak, so they all exercise the same loop.

#include "nav/run/runner.hpp"
#include "nav/sim/robot_model.hpp"

namespace nav::run {

/// The robot model nav-run --bus sim builds for `bundle` and `params` (true start = start plus
/// params.sim_start_error).
sim::RobotModelParams simulated_robot_params(const map::Bundle& bundle, const RunParams& params);

/// Runs `setup` against the simulated robot: setup.drives, clock, truth, placer and supervisor
/// are filled in here (whatever they held). Throws nav::Error only during set-up, like
/// run_mission. real_time_factor > 0 paces the simulation on the monotonic clock at that many
/// times real time (1: real time; the service, whose client lives in real time); 0: as fast as
/// the computer goes.
RunReport run_simulated(RunSetup setup, double real_time_factor = 0.0);

}  // namespace nav::run
