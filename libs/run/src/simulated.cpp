#include "nav/run/simulated.hpp"

#include <optional>

#include "nav/run/realtime_clock.hpp"
#include "nav/run/sensor_feed.hpp"
#include "nav/sim/model_drives.hpp"

namespace nav::run {
namespace {

// Simulated time: each cycle advances the robot model by one period.
class SimClock final : public CycleClock {
 public:
  explicit SimClock(sim::RobotModel& model) : model_(model) {}
  drive::MonoTime now() override { return sim::model_time(model_); }
  void next_cycle(double cycle_s) override { model_.advance(cycle_s); }

 private:
  sim::RobotModel& model_;
};

// Simulated time paced on the monotonic clock: a cycle of cycle_s lasts cycle_s / factor.
class PacedSimClock final : public CycleClock {
 public:
  PacedSimClock(sim::RobotModel& model, double factor) : model_(model), factor_(factor) {}
  drive::MonoTime now() override { return sim::model_time(model_); }
  void next_cycle(double cycle_s) override {
    model_.advance(cycle_s);
    wall_.next_cycle(cycle_s / factor_);
  }

 private:
  sim::RobotModel& model_;
  double factor_;
  RealtimeClock wall_;
};

// set_pose before a match: the simulated robot is put there (wheels stopped).
class ModelPlacer final : public RobotPlacer {
 public:
  explicit ModelPlacer(sim::RobotModel& model) : model_(model) {}
  void place(const geometry::Pose& pose) override { model_.reset(pose); }

 private:
  sim::RobotModel& model_;
};

}  // namespace

sim::RobotModelParams simulated_robot_params(const map::Bundle& bundle, const RunParams& params) {
  sim::RobotModelParams p;
  p.wheel_base_mm = bundle.map.robot.wheel_base_mm;
  p.max_wheel_speed_mm_s = bundle.map.robot.max_wheel_speed_mm_s;
  p.max_wheel_accel_mm_s2 = bundle.map.robot.max_wheel_accel_mm_s2;
  p.latency_s = params.sim_latency_s;
  p.ticks_per_mm = params.sim_ticks_per_mm;
  p.slip_stddev = params.sim_slip_stddev;
  p.seed = params.seed;
  return p;
}

RunReport run_simulated(RunSetup setup, double real_time_factor) {
  const RunParams& params = setup.params;
  // The simulated robot may truly stand elsewhere than it believes (dead-reckoning error at
  // start, sim.start_error in the parameters).
  const geometry::Pose true_start{setup.start.x_mm + params.sim_start_error.x_mm,
                                  setup.start.y_mm + params.sim_start_error.y_mm,
                                  setup.start.theta_rad + params.sim_start_error.theta_rad};
  sim::RobotModel model(simulated_robot_params(*setup.bundle, params), true_start);
  sim::ModelDrives drives(model);
  SimClock fast_clock(model);
  std::optional<PacedSimClock> paced;
  if (real_time_factor > 0) paced.emplace(model, real_time_factor);
  ModelPlacer placer(model);
  setup.drives = &drives;
  setup.clock = paced ? static_cast<CycleClock*>(&*paced) : &fast_clock;
  setup.placer = &placer;
  setup.truth = &model;
  // The simulated sensors of the parameters file look at the model and the scripted opponents;
  // with the detector on, the controller sees the opponents only through it.
  std::optional<SimSensorFeed> sensors;
  const sensing::SimSensorsConfig& sim_sensors = params.sim_sensors;
  if (setup.sensors == nullptr &&
      (sim_sensors.localisation_enabled || sim_sensors.detector_enabled)) {
    sensors.emplace(sim_sensors, model, params.seed);
    setup.sensors = &*sensors;
    setup.opponents_from_sensors = sim_sensors.detector_enabled;
    setup.margin_follows_sigma = sim_sensors.localisation_enabled;
  }
  // Simulated feedback is fresh every cycle; stale limits in cycles of the map's period.
  const double cycle_s = setup.bundle->map.robot.cycle_s;
  setup.supervisor = drive::SupervisorLimits{};
  setup.supervisor.odometry_stale_s = 3.0 * cycle_s;
  setup.supervisor.heartbeat_stale_s = 10.0 * cycle_s;
  return run_mission(setup);
}

}  // namespace nav::run
